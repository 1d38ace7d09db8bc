// Tests of common/dense/dense.h on a generated near-isometric pair whose true
// map is the identity (synthetic/shape.h's creature, pose 0 against pose 1):
// the map is close to the identity both ways and direct; against the mirror
// image of pose 1 it is close to the identity and mirrored; the same result
// on 1 and 2 threads; the refusals (too few pairs, another mesh, several
// components); and the coarse proxy route (lifted to the full mesh).
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "dense/dense.h"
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
  // The same map on two threads.
  params.threads = 2;
  const pfc::DenseMap two = pfc::run_dense(m, a, b, params);
  bool same = true;
  for (size_t i = 0; i < map.a_to_b.size(); ++i)
    same = same && two.a_to_b[i].vertex == map.a_to_b[i].vertex && two.a_to_b[i].bary == map.a_to_b[i].bary;
  CHECK(same);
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
  // Two connected components.
  std::vector<pfc::Mesh::Point> p = pfc::mesh_points(a);
  std::vector<pfc::Triangle> t = pfc::mesh_triangles(a);
  const int n = static_cast<int>(p.size());
  for (int i = 0; i < n; ++i) p.push_back(p[static_cast<size_t>(i)] + pfc::Mesh::Point(100, 0, 0));
  const size_t nt = t.size();
  for (size_t f = 0; f < nt; ++f) t.push_back({t[f][0] + n, t[f][1] + n, t[f][2] + n});
  const pfc::Mesh twice = pfc::mesh_from_triangles(p, t, "two");
  const pfc::Matches mt = identity_matches(twice, b, spread_vertices(a, 8));
  CHECK(contains(pfc_test::error_of([&] { pfc::run_dense(mt, twice, b, params); }),
                 "mesh a has 2 connected components"));
}
