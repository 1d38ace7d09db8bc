// Tests of common/eval/dense_evaluate.h: the dense map's C on constructed
// maps of a generated surface, its branches, coverage and tearing.
#include <cmath>
#include <map>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "eval/dense_evaluate.h"
#include "geometry/curvature.h"
#include "geometry/target_distances.h"
#include "synthetic/shape.h"

namespace {

// An ellipsoid (semi-axes 1.5, 1, 0.7) and its mirror x -> -x, exact on the
// subdivided icosahedron (its vertex set is symmetric under each reflection).
struct Surface {
  pfc::Mesh mesh = pfc::make_ellipsoid(1.5, 1.0, 0.7, 4);  // 2,562 vertices, edges ~0.08 < 0.05 d_g
  std::vector<int> sym;
  Surface() {
    std::map<std::array<long, 3>, int> at;
    auto key = [](const pfc::Mesh::Point& p) {
      return std::array<long, 3>{std::lround(p[0] * 1e6), std::lround(p[1] * 1e6), std::lround(p[2] * 1e6)};
    };
    for (auto vh : mesh.vertices()) at[key(mesh.point(vh))] = vh.idx();
    for (auto vh : mesh.vertices()) {
      pfc::Mesh::Point q = mesh.point(vh);
      q[0] = -q[0];
      sym.push_back(at.at(key(q)));
    }
  }
  int n() const { return static_cast<int>(mesh.n_vertices()); }
};

// A map as a pfc.map would hold it: vertex images only (face -1 is not read here).
pfc::DenseMap map_of(const pfc::Mesh& a, const pfc::Mesh& b, const std::vector<int>& image) {
  pfc::DenseMap m;
  m.a = pfc::mesh_info(a);
  m.b = pfc::mesh_info(b);
  m.orientation = "direct";
  for (int v : image) m.a_to_b.push_back({v, 0, {1, 0, 0}});
  for (int v = 0; v < static_cast<int>(b.n_vertices()); ++v) m.b_to_a.push_back({v, 0, {1, 0, 0}});
  return m;
}

std::vector<int> identity(int n) {
  std::vector<int> v(n);
  for (int i = 0; i < n; ++i) v[i] = i;
  return v;
}

}  // namespace

TEST_CASE("dense evaluation: the identity map has C 0, everything within, full coverage", "[dense]") {
  const Surface s;
  pfc::DenseEvaluationParams p;
  p.samples = 0;
  const pfc::DenseEvaluation ev = pfc::run_dense_evaluate(map_of(s.mesh, s.mesh, identity(s.n())), "m.json", s.mesh,
                                                          &s.mesh, {}, s.sym, 4.0, pfc::GeodesicMethod::FastMarching, p);
  CHECK(ev.C == 0.0);
  CHECK(ev.C_truth == 0.0);
  CHECK(ev.C_symmetric > 0.1);  // a vertex to its mirror: far
  CHECK(ev.orientation == "direct");
  CHECK(ev.n_evaluated == s.n());
  CHECK(ev.subset.method == "all");
  CHECK(ev.within == 1.0);
  CHECK(ev.coverage == 1.0);
  REQUIRE(ev.cumulative.size() == 26);
  CHECK(ev.cumulative.front().first == 0.0);
  CHECK(ev.cumulative.back().first == Approx(0.25));
  CHECK(ev.cumulative.front().second == 1.0);
  CHECK(ev.has_tearing);
  CHECK(ev.n_torn == 0);
  CHECK(ev.n_edges == static_cast<int>(s.mesh.n_edges()));
  CHECK(ev.area == Approx(pfc::surface_area(s.mesh)));
}

TEST_CASE("dense evaluation: a map sent through the symmetry is mirrored with C_symmetric 0", "[dense]") {
  const Surface s;
  pfc::DenseEvaluationParams p;
  p.samples = 0;
  const pfc::DenseEvaluation ev = pfc::run_dense_evaluate(map_of(s.mesh, s.mesh, s.sym), "m.json", s.mesh, &s.mesh,
                                                          {}, s.sym, 4.0, pfc::GeodesicMethod::FastMarching, p);
  CHECK(ev.orientation == "mirrored");
  CHECK(ev.C_symmetric == 0.0);
  CHECK(ev.C == 0.0);
  CHECK(ev.C_truth > 0.1);
  CHECK(ev.within == 1.0);
  CHECK(ev.n_torn == 0);  // an isometry does not tear
  // Without the symmetric map the same map is direct and bad.
  const pfc::DenseEvaluation no_sym = pfc::run_dense_evaluate(
      map_of(s.mesh, s.mesh, s.sym), "m.json", s.mesh, &s.mesh, {}, {}, 4.0, pfc::GeodesicMethod::FastMarching, p);
  CHECK(no_sym.orientation == "direct");
  CHECK(no_sym.C == Approx(ev.C_truth));
  CHECK(no_sym.within < 0.5);
}

TEST_CASE("dense evaluation: a map shifted by one edge, and a shifted mirror, give small C", "[dense]") {
  const Surface s;
  std::vector<int> shifted(s.n()), shifted_mirror(s.n());
  for (auto vh : s.mesh.vertices()) {
    const int nb = (*s.mesh.vv_range(vh).begin()).idx();  // one neighbour
    shifted[vh.idx()] = nb;
    shifted_mirror[vh.idx()] = s.sym[nb];
  }
  pfc::DenseEvaluationParams p;
  p.samples = 0;
  const double dg = 4.0;
  const pfc::DenseEvaluation d = pfc::run_dense_evaluate(map_of(s.mesh, s.mesh, shifted), "m.json", s.mesh, nullptr,
                                                         {}, s.sym, dg, pfc::GeodesicMethod::FastMarching, p);
  const double mel = pfc::mean_edge_length(s.mesh);
  CHECK(d.orientation == "direct");
  CHECK(d.C > 0.2 * mel / dg);
  CHECK(d.C < 2 * mel / dg);
  CHECK_FALSE(d.has_tearing);
  const pfc::DenseEvaluation m = pfc::run_dense_evaluate(map_of(s.mesh, s.mesh, shifted_mirror), "m.json", s.mesh,
                                                         nullptr, {}, s.sym, dg, pfc::GeodesicMethod::FastMarching, p);
  CHECK(m.orientation == "mirrored");
  CHECK(m.C_symmetric == Approx(d.C_truth));
  CHECK(m.C_truth > 0.1);
  // The curve rises from the share mapped exactly (none) to 1 and never falls.
  CHECK(d.cumulative.front().second == 0.0);
  CHECK(d.cumulative.back().second == 1.0);
  for (size_t k = 1; k < d.cumulative.size(); ++k) CHECK(d.cumulative[k].second >= d.cumulative[k - 1].second);
}

TEST_CASE("dense evaluation: C equals its definition on a path, truth and no-truth vertices", "[dense]") {
  // S: a path of 11 vertices, d(u, v) = |u - v|, d_g = 10, mirror v <-> 10 - v.
  const pfc::TargetDistances dist = [](int s, const std::vector<int>& t) {
    std::vector<double> out;
    for (int v : t) out.push_back(std::abs(v - s));
    return out;
  };
  std::vector<int> sym(11);
  for (int v = 0; v < 11; ++v) sym[v] = 10 - v;
  // S~ has 4 vertices: truth 0 -> 0, 1 -> 5, 2 -> -1 (none), 3 -> 9.
  const std::vector<int> truth{0, 1, -1, 9};
  pfc::DenseSubset subset;
  subset.vertices = {0, 2, 5, 10};
  const std::vector<int> image{0, 0, 1, 3, 3, 1, 3, 3, 3, 3, 2};  // #V(S) = 11
  // a=0 -> b0 -> t0: g 0, g' |0-10| = 10; a=2 -> b1 -> t1: g 1, g' |2-9| = 7;
  // a=5 -> b1 -> t1: g 4, g' |5-9| = 4; a=10 -> b2: no truth.
  const pfc::DenseEvaluation ev = pfc::evaluate_dense_errors(image, truth, sym, subset, 10.0, 4.0, dist);
  CHECK(ev.n_evaluated == 3);
  CHECK(ev.n_no_truth == 1);
  CHECK(ev.C_truth == Approx(5.0 / 30));
  CHECK(ev.C_symmetric == Approx(21.0 / 30));
  CHECK(ev.C == Approx(5.0 / 30));
  CHECK(ev.orientation == "direct");
  CHECK(ev.mean_error_sqrt_area == Approx(5.0 / 3 / 2));
  CHECK(ev.within == Approx(1.0 / 3));  // only g = 0 is < 0.5
  // shares with error <= x d_g: x = 0.1 -> errors 0, 1 (of 0, 1, 4)
  CHECK(ev.cumulative[10].first == Approx(0.1));
  CHECK(ev.cumulative[10].second == Approx(2.0 / 3));
  CHECK(pfc::dense_coverage(image, 4) == 1.0);
  CHECK(pfc::dense_coverage({0, 0, 3}, 4) == 0.5);
  CHECK_THROWS_AS(pfc::dense_coverage({0, 4}, 4), pfc::Error);
  CHECK_THROWS_AS(pfc::evaluate_dense_errors({0, 7}, truth, {}, subset, 10.0, 4.0, dist), pfc::Error);
}

TEST_CASE("dense evaluation: a torn map is counted, the subset is farthest-point samples", "[dense]") {
  const Surface s;
  // The upper half (z > 0) stays, the lower half goes to its point reflection:
  // the edges across z = 0 tear, the others do not.
  std::map<std::array<long, 3>, int> at;
  for (auto vh : s.mesh.vertices()) {
    const auto p = s.mesh.point(vh);
    at[{std::lround(p[0] * 1e6), std::lround(p[1] * 1e6), std::lround(p[2] * 1e6)}] = vh.idx();
  }
  std::vector<int> image(s.n());
  for (auto vh : s.mesh.vertices()) {
    const auto p = s.mesh.point(vh);
    image[vh.idx()] = p[2] > 1e-9 ? vh.idx()
                                  : at.at({std::lround(-p[0] * 1e6), std::lround(-p[1] * 1e6), std::lround(p[2] * 1e6)});
  }
  int crossing = 0;
  for (auto eh : s.mesh.edges()) {
    const auto h = s.mesh.halfedge_handle(eh, 0);
    const double z0 = s.mesh.point(s.mesh.from_vertex_handle(h))[2], z1 = s.mesh.point(s.mesh.to_vertex_handle(h))[2];
    crossing += (z0 > 1e-9) != (z1 > 1e-9);
  }
  pfc::DenseEvaluationParams p;
  p.all_up_to = 0;
  p.samples = 100;
  const pfc::DenseEvaluation ev = pfc::run_dense_evaluate(map_of(s.mesh, s.mesh, image), "m.json", s.mesh, &s.mesh,
                                                          {}, {}, 4.0, pfc::GeodesicMethod::FastMarching, p);
  // Every point of the cut (z = 0) is >= 1 from the z axis: its images are
  // >= 2 apart, far beyond 0.05 d_g = 0.2.
  CHECK(crossing > 0);
  CHECK(ev.n_torn == crossing);
  CHECK(ev.subset.method == "farthest_point_samples");
  CHECK(ev.subset.vertices.size() == 100);
  CHECK(ev.n_evaluated == 100);
}

TEST_CASE("dense evaluation: refuses a map made for other meshes", "[dense]") {
  const Surface s;
  const pfc::Mesh other = pfc::make_ellipsoid(1.5, 1.0, 0.6, 4);
  const pfc::DenseMap m = map_of(s.mesh, s.mesh, identity(s.n()));
  CHECK_THROWS_AS(pfc::run_dense_evaluate(m, "m.json", other, nullptr, {}, {}, 4.0, pfc::GeodesicMethod::FastMarching, {}),
                  pfc::Error);
  CHECK_THROWS_AS(pfc::run_dense_evaluate(m, "m.json", s.mesh, &other, {}, {}, 4.0, pfc::GeodesicMethod::FastMarching, {}),
                  pfc::Error);
  // A truth map of the wrong size for mesh b.
  CHECK_THROWS_AS(pfc::run_dense_evaluate(m, "m.json", s.mesh, nullptr, {0, 1}, {}, 4.0,
                                          pfc::GeodesicMethod::FastMarching, {}),
                  pfc::Error);
}

TEST_CASE("dense evaluation: vertices without an image are skipped, coverage counts the kept part", "[dense]") {
  const Surface s;
  // Mesh: the ellipsoid and a small copy of it far away (an island); the map
  // (as pfc-dense's largest-component fallback writes it) is the identity on
  // the ellipsoid and "no image" on the island, both ways.
  std::vector<pfc::Mesh::Point> p = pfc::mesh_points(s.mesh);
  std::vector<pfc::Triangle> t = pfc::mesh_triangles(s.mesh);
  const int n = s.n();
  for (int i = 0; i < n; ++i) p.push_back(0.1 * p[static_cast<size_t>(i)] + pfc::Mesh::Point(20, 0, 0));
  const size_t nt = t.size();
  for (size_t f = 0; f < nt; ++f) t.push_back({t[f][0] + n, t[f][1] + n, t[f][2] + n});
  const pfc::Mesh mesh = pfc::mesh_from_triangles(p, t, "island");
  std::vector<int> image = identity(n);
  image.resize(static_cast<size_t>(2 * n), -1);
  pfc::DenseMap m = map_of(mesh, mesh, image);
  for (int v = n; v < 2 * n; ++v) {
    m.a_to_b[static_cast<size_t>(v)] = pfc::SurfacePoint{};
    m.b_to_a[static_cast<size_t>(v)] = pfc::SurfacePoint{};
  }
  pfc::DenseEvaluationParams params;
  params.samples = 0;
  const pfc::DenseEvaluation ev =
      pfc::run_dense_evaluate(m, "m.json", mesh, &mesh, {}, {}, 4.0, pfc::GeodesicMethod::FastMarching, params);
  CHECK(ev.subset.method == "all");
  CHECK(ev.n_evaluated == n);
  CHECK(ev.n_without_image == n);
  CHECK(ev.C == 0.0);
  CHECK(ev.coverage == 1.0);  // all kept vertices of b are an image; the island does not count
  CHECK(ev.n_edges == static_cast<int>(s.mesh.n_edges()));
  CHECK(ev.n_torn == 0);
  CHECK(pfc::dense_evaluation_summary(ev).find(std::to_string(n) + " without an image") != std::string::npos);
  // Farthest-point samples come from the part with an image only.
  params.all_up_to = 0;
  params.samples = 50;
  const pfc::DenseEvaluation sampled =
      pfc::run_dense_evaluate(m, "m.json", mesh, nullptr, {}, {}, 4.0, pfc::GeodesicMethod::FastMarching, params);
  CHECK(sampled.subset.vertices.size() == 50);
  CHECK(sampled.n_evaluated == 50);
  CHECK(sampled.n_without_image == 0);
  // The pure functions.
  CHECK(pfc::dense_coverage({0, -1, 1}, 4) == 0.5);
  CHECK(pfc::dense_coverage({0, -1, 1}, 4, {1, 1, 0, 0}) == 1.0);
  CHECK(pfc::dense_coverage({0, -1}, 4, {1, 1, 1, 0}) == Approx(1.0 / 3));
  CHECK_THROWS_AS(pfc::dense_coverage({-2}, 4), pfc::Error);
}

TEST_CASE("dense evaluation: how isometric the truth is, scale aside", "[dense]") {
  const Surface s;
  pfc::DenseEvaluationParams p;
  p.samples = 0;
  const std::vector<int> id = identity(s.n());
  // One surface against itself, and against a copy twice its size: no change of distances.
  pfc::Mesh twice = s.mesh;
  for (auto vh : twice.vertices()) twice.set_point(vh, 2.0 * twice.point(vh));
  for (const pfc::Mesh* b : {&s.mesh, static_cast<const pfc::Mesh*>(&twice)}) {
    const pfc::DenseEvaluation ev = pfc::run_dense_evaluate(map_of(s.mesh, *b, id), "m.json", s.mesh, b, {}, {},
                                                            4.0, pfc::GeodesicMethod::FastMarching, p);
    REQUIRE(ev.has_isometry);
    CHECK(ev.isometry.n_sources == p.isometry_sources);
    CHECK(ev.isometry.n_pairs == static_cast<long>(p.isometry_sources) * (s.n() - 1));
    CHECK(ev.isometry.mean_distortion < 1e-9);
    CHECK(ev.isometry.mean_relative < 1e-9);
  }
  // Stretched along x by 1.3 (area-normalised): distances change by a few per cent.
  pfc::Mesh stretched = s.mesh;
  for (auto vh : stretched.vertices()) {
    pfc::Mesh::Point q = stretched.point(vh);
    q[0] *= 1.3;
    stretched.set_point(vh, q);
  }
  const pfc::DenseEvaluation st = pfc::run_dense_evaluate(map_of(s.mesh, stretched, id), "m.json", s.mesh,
                                                          &stretched, {}, {}, 4.0, pfc::GeodesicMethod::FastMarching, p);
  REQUIRE(st.has_isometry);
  CHECK(st.isometry.mean_relative > 0.03);
  CHECK(st.isometry.mean_relative < 0.3);
  CHECK(st.isometry.mean_distortion > 0.005);
  // Direct: the change of every pair, from the definition.
  pfc::GeodesicParams gp;
  const pfc::GeodesicSolver sa(s.mesh, gp), sb(stretched, gp);
  const double r = std::sqrt(pfc::surface_area(s.mesh) / pfc::surface_area(stretched));
  const pfc::TruthIsometry one = pfc::truth_isometry(sa, sb, id, {7}, r, 4.0, 1);
  const std::vector<double> da = sa.distances({7}), db = sb.distances({7});
  double sum = 0;
  for (int v = 0; v < s.n(); ++v)
    if (v != 7) sum += std::abs(da[v] - r * db[v]);
  CHECK(one.n_sources == 1);
  CHECK(one.mean_distortion == Approx(sum / (s.n() - 1) / 4.0));
  // Sources without truth are skipped; off when asked; a truth of the wrong size is refused.
  std::vector<int> partial = id;
  partial[7] = -1;
  CHECK(pfc::truth_isometry(sa, sb, partial, {7}, r, 4.0, 1).n_sources == 0);
  p.isometry_sources = 0;
  CHECK_FALSE(pfc::run_dense_evaluate(map_of(s.mesh, stretched, id), "m.json", s.mesh, &stretched, {}, {}, 4.0,
                                      pfc::GeodesicMethod::FastMarching, p)
                  .has_isometry);
  CHECK_THROWS_AS(pfc::truth_isometry(sa, sb, {0, 1}, {0}, r, 4.0, 1), pfc::Error);
}
