// Tests of common/dense/dense.h on a generated near-isometric pair whose true
// map is the identity (synthetic/shape.h's creature, pose 0 against pose 1):
// the map is close to the identity both ways and direct; against the mirror
// image of pose 1 it is close to the identity and mirrored; the same result
// on 1 and 2 threads; the refusals (too few pairs, another mesh, a largest
// component too small); the coarse proxy route (lifted to the full mesh); and
// meshes with islands and stray vertices, mapped on their largest component;
// Σ3 on one part of the shape grown by the feature points the map pairs;
// the one-to-one steps on two meshings of the creature (each pose decimated
// on its own): closer to the truth, more of the target reached, the vertex
// ids corners of the image's face within the target's vertex areas; on an
// ellipsoid, a Σ3 that mixes the identity with reflected pairs: the pairs the
// map contradicts (turned over or far) are dropped and the map made again is
// the identity.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "dense/dense.h"
#include "dense/functional_map.h"
#include "synthetic/remesh.h"
#include "synthetic/shape.h"
#include "test_support.h"

namespace {

// `count` Euclidean farthest points of `mesh`, from vertex 0.
std::vector<int> spread_vertices(const pfc::Mesh& mesh, int count) {
  const std::vector<pfc::Mesh::Point> p = pfc::mesh_points(mesh);
  std::vector<double> d(p.size(), std::numeric_limits<double>::infinity());
  std::vector<int> out;
  int next = 0;
  for (int s = 0; s < count; ++s) {
    out.push_back(next);
    double best = -1;
    for (size_t i = 0; i < p.size(); ++i) {
      d[i] = std::min(d[i], (p[i] - p[static_cast<size_t>(out.back())]).norm());
      if (d[i] > best) best = d[i], next = static_cast<int>(i);
    }
  }
  return out;
}

// Σ3 pairing vertex v of a with vertex v of b for each v of `vertices`.
pfc::Matches identity_matches(const pfc::Mesh& a, const pfc::Mesh& b, const std::vector<int>& vertices) {
  pfc::Matches m;
  m.stage = "sigma3";
  m.a.mesh = pfc::mesh_info(a);
  m.b.mesh = pfc::mesh_info(b);
  for (size_t i = 0; i < vertices.size(); ++i) {
    m.a.features.push_back({vertices[i], pfc::FeatureType::Max, 0, 0});
    m.b.features.push_back({vertices[i], pfc::FeatureType::Max, 0, 0});
    m.pairs.push_back({{static_cast<int>(i), static_cast<int>(i)}, 0, pfc::PairOrigin::Assignment, -1});
  }
  return m;
}

// `mesh` reflected in the plane x = 0, faces rewound so that they still face outwards.
pfc::Mesh mirrored(const pfc::Mesh& mesh) {
  std::vector<pfc::Mesh::Point> p = pfc::mesh_points(mesh);
  for (auto& x : p) x[0] = -x[0];
  std::vector<pfc::Triangle> t = pfc::mesh_triangles(mesh);
  for (auto& f : t) std::swap(f[1], f[2]);
  return pfc::mesh_from_triangles(p, t, "mirror");
}

// Mean over the source's vertices of |x(v) - x(image vertex of v)| on the
// source (the true map is the identity), / the source's bounding-box diagonal.
double identity_error(const pfc::Mesh& source, const std::vector<pfc::SurfacePoint>& map) {
  const std::vector<pfc::Mesh::Point> p = pfc::mesh_points(source);
  pfc::Mesh::Point lo = p[0], hi = p[0];
  for (const auto& x : p) lo.minimize(x), hi.maximize(x);
  double sum = 0;
  for (size_t v = 0; v < p.size(); ++v) sum += (p[v] - p[static_cast<size_t>(map[v].vertex)]).norm();
  return sum / static_cast<double>(p.size()) / (hi - lo).norm();
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

pfc::DenseParams small_params() {
  pfc::DenseParams p;
  p.k_end = 60;
  return p;
}

}  // namespace

TEST_CASE("dense: creature pose 0 -> pose 1, the map is near the identity and direct", "[dense]") {
  const pfc::Mesh a = pfc::make_creature(0, 4), b = pfc::make_creature(1, 4);
  const pfc::Matches m = identity_matches(a, b, spread_vertices(a, 12));
  pfc::DenseParams params = small_params();
  params.threads = 1;
  const pfc::DenseMap map = pfc::run_dense(m, a, b, params);
  REQUIRE(map.a_to_b.size() == a.n_vertices());
  REQUIRE(map.b_to_a.size() == b.n_vertices());
  CHECK(map.orientation == "direct");
  const double e_ab = identity_error(a, map.a_to_b), e_ba = identity_error(b, map.b_to_a);
  INFO("mean error a->b " << e_ab << ", b->a " << e_ba);
  CHECK(e_ab < 0.01);
  CHECK(e_ba < 0.01);
  for (const pfc::SurfacePoint& sp : map.a_to_b) {
    REQUIRE(sp.face >= 0);
    REQUIRE(sp.face < static_cast<int>(b.n_faces()));
    CHECK(sp.bary[0] + sp.bary[1] + sp.bary[2] == Approx(1));
  }
  CHECK(map.method["direct_share"]["a_to_b"].get<double>() > 0.9);
  CHECK(map.warnings.empty());
  // Σ3 recorded as kept mirrored while the map turns direct: the map says so.
  {
    pfc::Matches rec = m;
    rec.summary = pfc::json{{"orientation", {{"kept", "mirrored"}}}};
    const pfc::DenseMap flagged = pfc::run_dense(rec, a, b, params);
    REQUIRE(flagged.warnings.size() == 1);
    CHECK(flagged.warnings[0]["code"] == "map_orientation_differs");
    CHECK(flagged.warnings[0]["severity"] == "untrusted");
    rec.summary["orientation"]["kept"] = "direct";
    CHECK(pfc::run_dense(rec, a, b, params).warnings.empty());
  }
  // The same map on two threads.
  params.threads = 2;
  const pfc::DenseMap two = pfc::run_dense(m, a, b, params);
  bool same = true;
  for (size_t i = 0; i < map.a_to_b.size(); ++i)
    same = same && two.a_to_b[i].vertex == map.a_to_b[i].vertex && two.a_to_b[i].bary == map.a_to_b[i].bary;
  CHECK(same);
}

TEST_CASE("dense: Σ3 on one end of the shape, the feature pairs the map makes are added and correct", "[dense]") {
  const pfc::Mesh a = pfc::make_creature(0, 4), b = pfc::make_creature(1, 4);
  // Σ3: the 6 vertices nearest to vertex 0; the other features: 40 spread
  // vertices, in the same order on both sides (the true map is the identity).
  const std::vector<pfc::Mesh::Point> p = pfc::mesh_points(a);
  std::vector<int> order(p.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int x, int y) {
    return (p[static_cast<size_t>(x)] - p[0]).sqrnorm() < (p[static_cast<size_t>(y)] - p[0]).sqrnorm();
  });
  pfc::Matches m = identity_matches(a, b, std::vector<int>(order.begin(), order.begin() + 6));
  for (int v : spread_vertices(a, 40)) {
    if (std::find(order.begin(), order.begin() + 6, v) != order.begin() + 6) continue;
    m.a.features.push_back({v, pfc::FeatureType::Max, 0, 0});
    m.b.features.push_back({v, pfc::FeatureType::Max, 0, 0});
  }
  pfc::DenseParams params = small_params();
  params.augment_rounds = 0;
  const double e_plain = identity_error(a, pfc::run_dense(m, a, b, params).a_to_b);
  params.augment_rounds = 3;
  const pfc::DenseMap map = pfc::run_dense(m, a, b, params);
  const double e_grown = identity_error(a, map.a_to_b);
  INFO("mean error without added pairs " << e_plain << ", with " << e_grown);
  int added = 0, wrong = 0;
  for (const auto& round : map.method["augment_rounds"])
    for (const auto& pair : round["added"]) {
      ++added;
      if (pair[0].get<int>() != pair[1].get<int>()) ++wrong;
    }
  CHECK(added >= 20);
  CHECK(wrong == 0);
  CHECK(e_grown < 0.01);
  CHECK(map.orientation == "direct");
}

TEST_CASE("dense: against the mirror image the map follows Σ3 and is mirrored", "[dense]") {
  const pfc::Mesh a = pfc::make_creature(0, 4), b = mirrored(pfc::make_creature(1, 4));
  const pfc::DenseMap map = pfc::run_dense(identity_matches(a, b, spread_vertices(a, 12)), a, b, small_params());
  CHECK(map.orientation == "mirrored");
  CHECK(identity_error(a, map.a_to_b) < 0.01);
  CHECK(map.method["direct_share"]["a_to_b"].get<double>() < 0.1);
}

TEST_CASE("dense: a mesh above coarse_vertices is computed on a proxy and lifted", "[dense]") {
  const pfc::Mesh a = pfc::make_creature(0, 4), b = pfc::make_creature(1, 4);
  pfc::DenseParams params = small_params();
  params.coarse_vertices = 1200;  // both meshes have 2562 vertices
  const pfc::DenseMap map = pfc::run_dense(identity_matches(a, b, spread_vertices(a, 12)), a, b, params);
  CHECK(map.method["coarse"]["a"]["proxy"].get<bool>());
  CHECK(map.method["coarse"]["a"]["n_vertices"].get<int>() <= 1200);
  CHECK(map.orientation == "direct");
  CHECK(identity_error(a, map.a_to_b) < 0.015);
  CHECK(identity_error(b, map.b_to_a) < 0.015);
}

TEST_CASE("dense: refusals", "[dense]") {
  const pfc::Mesh a = pfc::make_creature(0, 3), b = pfc::make_creature(1, 3);
  const pfc::DenseParams params = small_params();
  // Too few pairs.
  const pfc::Matches few = identity_matches(a, b, spread_vertices(a, 3));
  CHECK(contains(pfc_test::error_of([&] { pfc::run_dense(few, a, b, params); }),
                 "3 correspondences, the dense map needs at least 4"));
  // Meshes the matches were not made on.
  const pfc::Matches m = identity_matches(a, b, spread_vertices(a, 8));
  const pfc::Mesh other = pfc::make_creature(2, 3);
  CHECK(contains(pfc_test::error_of([&] { pfc::run_dense(m, a, other, params); }),
                 "not made on this mesh b"));
  // A largest component with too few vertices.
  std::vector<pfc::Mesh::Point> p = pfc::mesh_points(a);
  p.push_back({0, 0, 0});  // a stray vertex
  const pfc::Mesh stray = pfc::mesh_from_triangles(p, pfc::mesh_triangles(a), "stray");
  pfc::DenseParams big = params;
  big.k_end = static_cast<int>(a.n_vertices());
  big.k_start = big.k_end - 1;
  big.coarse_vertices = big.k_end + 2;
  const pfc::Matches ms = identity_matches(stray, b, spread_vertices(a, 8));
  CHECK(contains(pfc_test::error_of([&] { pfc::run_dense(ms, stray, b, big); }),
                 "mesh a has " + std::to_string(a.n_vertices()) + " vertices in its largest component, fewer than --k-start + 2"));
}

TEST_CASE("dense: a basis larger than a small mesh is lowered to its vertex count - 2", "[dense]") {
  // 162 vertices each (the creature at 2 subdivisions), 200 eigenfunctions asked.
  const pfc::Mesh a = pfc::make_creature(0, 2), b = pfc::make_creature(1, 2);
  REQUIRE(a.n_vertices() == 162);
  pfc::DenseParams params;
  params.k_end = 200;
  const pfc::Matches m = identity_matches(a, b, spread_vertices(a, 12));
  const pfc::DenseMap map = pfc::run_dense(m, a, b, params);
  CHECK(map.method["params"]["k_end"].get<int>() == 160);
  CHECK(map.method["params"]["augment_k_end"].get<int>() == std::min(60, 160));
  REQUIRE(map.a_to_b.size() == a.n_vertices());
  // The creature's poses share their vertices: the map is near the identity.
  CHECK(identity_error(a, map.a_to_b) < 0.01);
  CHECK(identity_error(b, map.b_to_a) < 0.01);
}

namespace {

// `surface` with a small island (a tetrahedron far away, 4 vertices, 4 faces)
// and a stray vertex (no face): island first (the surface's ids shifted by 4)
// or after the surface; the stray vertex last.
pfc::Mesh with_island(const pfc::Mesh& surface, bool island_first) {
  const std::vector<pfc::Mesh::Point> sp = pfc::mesh_points(surface);
  const std::vector<pfc::Triangle> st = pfc::mesh_triangles(surface);
  std::vector<pfc::Mesh::Point> p;
  std::vector<pfc::Triangle> t;
  auto add_surface = [&] {
    const int o = static_cast<int>(p.size());
    p.insert(p.end(), sp.begin(), sp.end());
    for (const auto& f : st) t.push_back({f[0] + o, f[1] + o, f[2] + o});
  };
  auto add_island = [&] {
    const int o = static_cast<int>(p.size());
    const double s = 0.05;
    for (const pfc::Mesh::Point& q : {pfc::Mesh::Point(0, 0, 0), pfc::Mesh::Point(s, 0, 0),
                                      pfc::Mesh::Point(0, s, 0), pfc::Mesh::Point(0, 0, s)})
      p.push_back(q + pfc::Mesh::Point(10, 10, 10));
    for (const pfc::Triangle& f : {pfc::Triangle{0, 2, 1}, pfc::Triangle{0, 1, 3}, pfc::Triangle{0, 3, 2},
                                   pfc::Triangle{1, 2, 3}})
      t.push_back({f[0] + o, f[1] + o, f[2] + o});
  };
  if (island_first) add_island();
  add_surface();
  if (!island_first) add_island();
  p.push_back({-10, -10, -10});  // the stray vertex
  return pfc::mesh_from_triangles(p, t, "with_island");
}

bool same_point(const pfc::SurfacePoint& x, const pfc::SurfacePoint& y, int vertex_offset, int face_offset) {
  return x.vertex == y.vertex + vertex_offset && x.face == y.face + face_offset && x.bary == y.bary;
}

}  // namespace

TEST_CASE("dense: islands and a stray vertex: the largest component mapped as the clean one, the rest without image",
          "[dense]") {
  const pfc::Mesh ca = pfc::make_creature(0, 4), cb = pfc::make_creature(1, 4);
  const std::vector<int> land = spread_vertices(ca, 12);
  pfc::DenseParams params = small_params();
  const pfc::DenseMap clean = pfc::run_dense(identity_matches(ca, cb, land), ca, cb, params);
  // a: island first (the surface from vertex 4, face 4); b: island after the surface.
  const pfc::Mesh a = with_island(ca, true), b = with_island(cb, false);
  const int nca = static_cast<int>(ca.n_vertices()), ncb = static_cast<int>(cb.n_vertices());
  pfc::Matches m;
  m.stage = "sigma3";
  m.a.mesh = pfc::mesh_info(a);
  m.b.mesh = pfc::mesh_info(b);
  for (size_t i = 0; i < land.size(); ++i) {
    m.a.features.push_back({land[i] + 4, pfc::FeatureType::Max, 0, 0});
    m.b.features.push_back({land[i], pfc::FeatureType::Max, 0, 0});
    m.pairs.push_back({{static_cast<int>(i), static_cast<int>(i)}, 0, pfc::PairOrigin::Assignment, -1});
  }
  m.warnings = pfc::json::array({pfc::json{{"code", "components"}, {"mesh", "a"}, {"message", "note"}}});
  const pfc::DenseMap map = pfc::run_dense(m, a, b, params);
  REQUIRE(map.a_to_b.size() == a.n_vertices());
  REQUIRE(map.b_to_a.size() == b.n_vertices());
  CHECK(map.orientation == clean.orientation);
  // The kept part: exactly the clean map, in the input's ids.
  bool same_ab = true, same_ba = true;
  for (int v = 0; v < nca; ++v) same_ab = same_ab && same_point(map.a_to_b[static_cast<size_t>(v + 4)], clean.a_to_b[static_cast<size_t>(v)], 0, 0);
  for (int v = 0; v < ncb; ++v) same_ba = same_ba && same_point(map.b_to_a[static_cast<size_t>(v)], clean.b_to_a[static_cast<size_t>(v)], 4, 4);
  CHECK(same_ab);
  CHECK(same_ba);
  // The island and the stray vertex: no image.
  for (int v : {0, 1, 2, 3, nca + 4}) {
    INFO("a vertex " << v);
    CHECK_FALSE(pfc::has_image(map.a_to_b[static_cast<size_t>(v)]));
    CHECK(map.a_to_b[static_cast<size_t>(v)].face == -1);
    CHECK(map.a_to_b[static_cast<size_t>(v)].bary == std::array<double, 3>{0, 0, 0});
  }
  for (int v : {ncb, ncb + 1, ncb + 2, ncb + 3, ncb + 4}) CHECK_FALSE(pfc::has_image(map.b_to_a[static_cast<size_t>(v)]));
  // No image lands on the island or the stray vertex.
  for (const pfc::SurfacePoint& sp : map.a_to_b)
    if (pfc::has_image(sp)) CHECK(sp.vertex < ncb);
  // Recorded in the method, the warnings copied.
  REQUIRE(map.method.contains("components"));
  const pfc::json& c = map.method["components"];
  CHECK(c["a"]["n_without_image"] == 5);
  CHECK(c["b"]["n_without_image"] == 5);
  CHECK(c["a"]["n_components"] == 2);
  CHECK(c["a"]["n_stray_vertices"] == 1);
  CHECK(c["a"]["kept_lowest_vertex"] == 4);
  CHECK(c["a"]["area_share_kept"].get<double>() < 1);
  CHECK(c["a"]["area_share_kept"].get<double>() > 0.99);
  CHECK(c["pairs_outside"].empty());
  CHECK(map.warnings == m.warnings);
  CHECK_FALSE(clean.method.contains("components"));
  CHECK(clean.warnings.empty());
}

TEST_CASE("dense: the bijective ZoomOut keeps each map near the other's inverse", "[dense]") {
  // Creature pose 0 -> pose 1 (one triangulation: the true map is the
  // identity and one-to-one). Measured: the bijective maps come back about
  // twice as close to where they started (round trip 3.6e-5 against 7.0e-5
  // of the diagonal) and reach at least as many of the target's vertices.
  const pfc::Mesh a = pfc::make_creature(0, 4), b = pfc::make_creature(1, 4);
  const pfc::Matches m = identity_matches(a, b, spread_vertices(a, 12));
  auto measure = [&](bool bijective, double& coverage, double& round_trip) {
    pfc::DenseParams params = small_params();
    params.bijective = bijective;
    const pfc::DenseMap map = pfc::run_dense(m, a, b, params);
    std::vector<char> hit(b.n_vertices(), 0);
    for (const pfc::SurfacePoint& sp : map.a_to_b) hit[static_cast<size_t>(sp.vertex)] = 1;
    coverage = static_cast<double>(std::count(hit.begin(), hit.end(), 1)) / static_cast<double>(hit.size());
    std::vector<pfc::SurfacePoint> back(map.a_to_b.size());
    for (size_t v = 0; v < back.size(); ++v) back[v] = map.b_to_a[static_cast<size_t>(map.a_to_b[v].vertex)];
    round_trip = identity_error(a, back);
  };
  double cov_plain = 0, trip_plain = 0, cov_bij = 0, trip_bij = 0;
  measure(false, cov_plain, trip_plain);
  measure(true, cov_bij, trip_bij);
  INFO("coverage " << cov_plain << " -> " << cov_bij << ", round trip " << trip_plain << " -> " << trip_bij);
  CHECK(cov_bij >= cov_plain);
  CHECK(trip_bij < 0.75 * trip_plain);
}

namespace {

// Share of the target's vertices (n_target) that are some image's vertex.
double vertex_coverage(const std::vector<pfc::SurfacePoint>& map, size_t n_target) {
  std::vector<char> hit(n_target, 0);
  for (const pfc::SurfacePoint& sp : map) hit[static_cast<size_t>(sp.vertex)] = 1;
  return static_cast<double>(std::count(hit.begin(), hit.end(), 1)) / static_cast<double>(n_target);
}

// Two meshings of the creature: pose 0 and pose 1 each decimated on its own
// to 70 % of the vertices (quadric decimation: dense where curved, each pose
// its own triangulation), with 12 Σ3 pairs at vertices both keep. The truth
// of A's vertex i is where its input vertex lies on pose 1.
struct Remeshed {
  pfc::Decimated a, b;
  pfc::Matches m;
  std::vector<pfc::Mesh::Point> truth;  // #V(A): the true image of each vertex of A
};

Remeshed remeshed_creature() {
  const pfc::Mesh p0 = pfc::make_creature(0, 4), p1 = pfc::make_creature(1, 4);
  pfc::DecimateParams dp;
  dp.target_vertices = static_cast<int>(0.7 * static_cast<double>(p0.n_vertices()));
  Remeshed r{pfc::decimate(p0, dp), pfc::decimate(p1, dp), {}, {}};
  std::vector<int> in_b(p1.n_vertices(), -1);
  for (size_t j = 0; j < r.b.vertex_map.size(); ++j) in_b[static_cast<size_t>(r.b.vertex_map[j])] = static_cast<int>(j);
  r.m.stage = "sigma3";
  r.m.a.mesh = pfc::mesh_info(r.a.mesh);
  r.m.b.mesh = pfc::mesh_info(r.b.mesh);
  for (int v : spread_vertices(r.a.mesh, 40)) {
    const int j = in_b[static_cast<size_t>(r.a.vertex_map[static_cast<size_t>(v)])];
    if (j < 0 || r.m.pairs.size() == 12) continue;
    const int k = static_cast<int>(r.m.pairs.size());
    r.m.a.features.push_back({v, pfc::FeatureType::Max, 0, 0});
    r.m.b.features.push_back({j, pfc::FeatureType::Max, 0, 0});
    r.m.pairs.push_back({{k, k}, 0, pfc::PairOrigin::Assignment, -1});
  }
  const std::vector<pfc::Mesh::Point> q = pfc::mesh_points(p1);
  for (int o : r.a.vertex_map) r.truth.push_back(q[static_cast<size_t>(o)]);
  return r;
}

// Mean distance between the image vertices and the truth.
double remeshed_error(const Remeshed& r, const pfc::DenseMap& map) {
  const std::vector<pfc::Mesh::Point> pb = pfc::mesh_points(r.b.mesh);
  double sum = 0;
  for (size_t v = 0; v < map.a_to_b.size(); ++v) sum += (r.truth[v] - pb[static_cast<size_t>(map.a_to_b[v].vertex)]).norm();
  return sum / static_cast<double>(map.a_to_b.size());
}

}  // namespace

TEST_CASE("dense: one-to-one vertex ids are corners of the image's face, within the target's areas", "[dense]") {
  // The continuous map (faces, barycentrics) is the same with and without;
  // each vertex id is a corner of its face; no vertex of B takes more images
  // than its area allows, but for those that fell back to their nearest
  // corner; more of B is reached.
  const Remeshed r = remeshed_creature();
  REQUIRE(r.m.pairs.size() == 12);
  const pfc::Mesh& b = r.b.mesh;
  pfc::DenseParams params = small_params();
  params.one_to_one = false;
  const pfc::DenseMap nearest = pfc::run_dense(r.m, r.a.mesh, b, params);
  params.one_to_one = true;
  const pfc::DenseMap spread = pfc::run_dense(r.m, r.a.mesh, b, params);
  const std::vector<pfc::Triangle> tb = pfc::mesh_triangles(b);
  const std::vector<pfc::Mesh::Point> pb = pfc::mesh_points(b);
  bool same_points = true, corners = true, nearest_corner = true;
  std::vector<int> uses(b.n_vertices(), 0);
  for (size_t v = 0; v < r.a.mesh.n_vertices(); ++v) {
    const pfc::SurfacePoint &x = nearest.a_to_b[v], &y = spread.a_to_b[v];
    same_points = same_points && x.face == y.face && x.bary == y.bary;
    const pfc::Triangle& t = tb[static_cast<size_t>(y.face)];
    corners = corners && (y.vertex == t[0] || y.vertex == t[1] || y.vertex == t[2]);
    const pfc::Mesh::Point p = x.bary[0] * pb[t[0]] + x.bary[1] * pb[t[1]] + x.bary[2] * pb[t[2]];
    for (int c : t) nearest_corner = nearest_corner && (pb[static_cast<size_t>(x.vertex)] - p).norm() <= (pb[c] - p).norm() + 1e-12;
    ++uses[static_cast<size_t>(y.vertex)];
  }
  CHECK(same_points);
  CHECK(corners);
  CHECK(nearest_corner);
  // Capacities as pfc-dense computes them: B's vertex areas in units of A's mean.
  auto areas = [](const pfc::Mesh& mesh) {
    const std::vector<pfc::Mesh::Point> p = pfc::mesh_points(mesh);
    Eigen::VectorXd out = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(p.size()));
    for (const pfc::Triangle& t : pfc::mesh_triangles(mesh))
      for (int v : t) out[v] += (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]).norm() / 6;
    return out;
  };
  const std::vector<int> cap = pfc::area_capacity(areas(b), areas(r.a.mesh));
  long over = 0;
  for (size_t j = 0; j < uses.size(); ++j) over += std::max(0, uses[j] - cap[j]);
  const int kept = spread.method["one_to_one"]["a_to_b"]["kept_nearest"].get<int>();
  CHECK(over <= kept);
  const double before = vertex_coverage(nearest.a_to_b, b.n_vertices()),
               after = vertex_coverage(spread.a_to_b, b.n_vertices());
  INFO("coverage " << before << " -> " << after << ", kept nearest " << kept << ", over capacity " << over);
  CHECK(after > before + 0.01);
  CHECK(spread.method["one_to_one"]["a_to_b"]["covered"].get<double>() / static_cast<double>(b.n_vertices()) ==
        Approx(after));
}

TEST_CASE("dense: one-to-one ZoomOut steps bring a remeshed pair closer to the truth", "[dense]") {
  // Measured: mean error 0.0112 -> 0.0101 (mesh units), coverage 0.906 -> 0.919.
  const Remeshed r = remeshed_creature();
  pfc::DenseParams params = small_params();
  params.one_to_one = false;  // nearest corners: the coverage is the ZoomOut map's own
  params.zoomout_one_to_one = false;
  const pfc::DenseMap plain = pfc::run_dense(r.m, r.a.mesh, r.b.mesh, params);
  params.zoomout_one_to_one = true;
  const pfc::DenseMap spread = pfc::run_dense(r.m, r.a.mesh, r.b.mesh, params);
  const size_t nb = r.b.mesh.n_vertices();
  const double cov0 = vertex_coverage(plain.a_to_b, nb), cov1 = vertex_coverage(spread.a_to_b, nb);
  const double e0 = remeshed_error(r, plain), e1 = remeshed_error(r, spread);
  INFO("coverage " << cov0 << " -> " << cov1 << ", error " << e0 << " -> " << e1);
  CHECK(cov1 > cov0);
  CHECK(e1 < 0.95 * e0);
}

TEST_CASE("dense: Σ3 pairs the map contradicts are dropped and the map made again without them", "[dense]") {
  // An ellipsoid against itself: the identity and the reflection y -> -y are
  // both isometries, and Σ3 chooses. 10 pairs spread over x < 0.2 are the
  // identity; 6 more, spread over x > 0.6 away from the plane y = 0, are
  // reflected (vertex v to the vertex at v's mirror image): a result that
  // mixes the two, each on its own part of the surface.
  const pfc::Mesh a = pfc::make_ellipsoid(1.5, 1.0, 0.7, 4), b = a;
  const std::vector<pfc::Mesh::Point> p = pfc::mesh_points(a);
  auto vertex_at = [&](const pfc::Mesh::Point& q) {
    int best = 0;
    for (size_t i = 0; i < p.size(); ++i)
      if ((p[i] - q).sqrnorm() < (p[static_cast<size_t>(best)] - q).sqrnorm()) best = static_cast<int>(i);
    return best;
  };
  std::vector<int> direct, reflected;
  for (int v : spread_vertices(a, 200)) {
    const pfc::Mesh::Point& q = p[static_cast<size_t>(v)];
    if (q[0] < 0.2 && direct.size() < 10) direct.push_back(v);
    if (q[0] > 0.6 && std::abs(q[1]) > 0.3 && reflected.size() < 6) reflected.push_back(v);
  }
  REQUIRE(direct.size() == 10);
  REQUIRE(reflected.size() == 6);
  pfc::Matches m = identity_matches(a, b, direct);
  for (int v : reflected) {
    const pfc::Mesh::Point& q = p[static_cast<size_t>(v)];
    const int w = vertex_at(pfc::Mesh::Point(q[0], -q[1], q[2]));
    const int k = static_cast<int>(m.a.features.size());
    m.a.features.push_back({v, pfc::FeatureType::Max, 0, 0});
    m.b.features.push_back({w, pfc::FeatureType::Max, 0, 0});
    m.pairs.push_back({{k, k}, 0, pfc::PairOrigin::Assignment, -1});
  }
  pfc::DenseParams params = small_params();
  params.contradiction_radius = 0;
  const pfc::DenseMap mixed = pfc::run_dense(m, a, b, params);
  CHECK_FALSE(mixed.method.contains("contradicted_pairs"));
  params.contradiction_radius = 0.1;
  const pfc::DenseMap map = pfc::run_dense(m, a, b, params);
  REQUIRE(map.method.contains("contradicted_pairs"));
  const pfc::json& rec = map.method["contradicted_pairs"];
  INFO(rec.dump());
  CHECK(rec["dropped"] == true);
  CHECK(rec["radius"] == 0.1);
  CHECK(rec["first_direct_share"] == mixed.method["direct_share"]);
  // All 6 reflected pairs and no pair of the identity (measured: 5 turned
  // over, the map direct around pair 11 but far from its partner both ways).
  std::vector<int> turned;
  int n_turned = 0, n_far = 0;
  for (const pfc::json& t : rec["pairs"]) {
    turned.push_back(t["pair"].get<int>());
    CHECK(t["a"] == t["pair"]);  // identity_matches numbers pair k's features k
    const std::string why = t["why"].get<std::string>();
    if (why.find("turned") != std::string::npos) {
      ++n_turned;
      CHECK(t["direct_share_a"].get<double>() < 0.5);
      CHECK(t["direct_share_b"].get<double>() < 0.5);
    }
    if (why.find("far") != std::string::npos) {
      ++n_far;
      CHECK(t["distance_a"].get<double>() > 0.1);
      CHECK(t["distance_b"].get<double>() > 0.1);
    }
  }
  CHECK(turned == std::vector<int>{10, 11, 12, 13, 14, 15});
  CHECK(n_turned >= 4);
  CHECK(n_far >= 1);
  // Without them the map is the identity, direct, everywhere.
  CHECK(map.orientation == "direct");
  CHECK(map.method["direct_share"]["a_to_b"].get<double>() > 0.9);
  CHECK(map.method["direct_share"]["b_to_a"].get<double>() > 0.9);
  CHECK(identity_error(a, map.a_to_b) < 0.01);
  CHECK(identity_error(a, mixed.a_to_b) > 2 * identity_error(a, map.a_to_b));
  // A consistent Σ3 has nothing turned: the map is made once.
  const pfc::DenseMap clean = pfc::run_dense(identity_matches(a, b, direct), a, b, params);
  CHECK(clean.method["contradicted_pairs"]["pairs"].empty());
  CHECK(clean.method["contradicted_pairs"]["dropped"] == false);
  // Fewer than min_pairs left: reported, not dropped.
  params.min_pairs = static_cast<int>(m.pairs.size() - turned.size()) + 1;
  const pfc::DenseMap kept = pfc::run_dense(m, a, b, params);
  CHECK(kept.method["contradicted_pairs"]["dropped"] == false);
  CHECK(kept.method["contradicted_pairs"]["pairs"] == rec["pairs"]);
  CHECK(kept.method["direct_share"] == mixed.method["direct_share"]);
  // Most of Σ3 turned over: 6 pairs of the identity spread over x < 0.2 (and
  // the other 4 as unpaired features), 8 reflected ones crowded at the end
  // x > 1.15. The map turns as most of the surface does (direct), so it
  // drops the 8 and is the identity again, and it says that it outvoted Σ3.
  std::vector<int> tip;
  for (int v : spread_vertices(a, 400)) {
    const pfc::Mesh::Point& q = p[static_cast<size_t>(v)];
    if (q[0] > 1.15 && std::abs(q[1]) > 0.15 && tip.size() < 8) tip.push_back(v);
  }
  REQUIRE(tip.size() == 8);
  pfc::Matches most = identity_matches(a, b, std::vector<int>(direct.begin(), direct.begin() + 6));
  for (int v : tip) {
    const pfc::Mesh::Point& q = p[static_cast<size_t>(v)];
    const int k = static_cast<int>(most.a.features.size());
    most.a.features.push_back({v, pfc::FeatureType::Max, 0, 0});
    most.b.features.push_back({vertex_at(pfc::Mesh::Point(q[0], -q[1], q[2])), pfc::FeatureType::Max, 0, 0});
    most.pairs.push_back({{k, k}, 0, pfc::PairOrigin::Assignment, -1});
  }
  for (size_t i = 6; i < direct.size(); ++i) {
    most.a.features.push_back({direct[i], pfc::FeatureType::Max, 0, 0});
    most.b.features.push_back({direct[i], pfc::FeatureType::Max, 0, 0});
  }
  params.min_pairs = 4;
  const pfc::DenseMap outvoted = pfc::run_dense(most, a, b, params);
  INFO(outvoted.method["contradicted_pairs"].dump());
  CHECK(outvoted.method["contradicted_pairs"]["dropped"] == true);
  CHECK(outvoted.method["contradicted_pairs"]["pairs"].size() == 8);
  CHECK(outvoted.orientation == "direct");
  CHECK(identity_error(a, outvoted.a_to_b) < 0.01);
  REQUIRE(outvoted.warnings.size() == 1);
  CHECK(outvoted.warnings[0]["code"] == "map_dropped_most");
  CHECK(outvoted.warnings[0]["severity"] == "untrusted");
  CHECK(outvoted.warnings[0]["n_dropped"] == 8);
  CHECK(outvoted.warnings[0]["n_sigma3"] == 14);
  CHECK(outvoted.warnings[0]["orientation_record"] == nullptr);
  // Σ3 recorded as kept mirrored (as most of its pairs, the dropped ones,
  // turn): the record describes those, so the map is not flagged for
  // turning otherwise; the warning above says what the record was.
  most.summary = pfc::json{{"orientation", {{"kept", "mirrored"}}}};
  const pfc::DenseMap recorded = pfc::run_dense(most, a, b, params);
  REQUIRE(recorded.warnings.size() == 1);
  CHECK(recorded.warnings[0]["code"] == "map_dropped_most");
  CHECK(recorded.warnings[0]["orientation_record"] == "mirrored");
  CHECK(recorded.warnings[0]["map_orientation"] == "direct");
  CHECK(map.warnings.empty());  // 5 or 6 of 16: a minority
}
