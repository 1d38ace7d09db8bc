// Tests of common/target_distances: the limited, growing propagations give
// exactly the full field's distances, on shapes built in code.
#include <cmath>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "geometry/geodesic.h"
#include "synthetic/shape.h"
#include "geometry/target_distances.h"

namespace {

using pfc::Mesh;

// Two unit icospheres 10 apart in one mesh (two components).
Mesh two_spheres() {
  Mesh a = pfc::make_icosphere(1.0, 3);
  Mesh out = a;
  std::vector<Mesh::VertexHandle> vh;
  for (auto v : a.vertices()) vh.push_back(out.add_vertex(a.point(v) + Mesh::Point(10, 0, 0)));
  for (auto f : a.faces()) {
    std::vector<Mesh::VertexHandle> fv;
    for (auto v : a.fv_range(f)) fv.push_back(vh[v.idx()]);
    out.add_face(fv);
  }
  return out;
}

}  // namespace

TEST_CASE("target distances: equal the full field bit for bit, whatever the first limit", "[geodesic]") {
  const Mesh mesh = pfc::make_creature(2, 3);  // limbs: geodesics much longer than straight lines
  const pfc::GeodesicSolver solver(mesh);
  const int n = solver.n_vertices();
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick(0, n - 1);
  for (int trial = 0; trial < 12; ++trial) {
    const int s = pick(rng);
    const std::vector<int> targets = {pick(rng), pick(rng), s, pick(rng)};
    const std::vector<double> full = solver.distances({s});
    for (double first : {1e-3, 0.05, 0.3, 5.0}) {
      pfc::TargetDistanceParams p;
      p.first_limit = first;
      const std::vector<double> g = pfc::distances_to_targets(solver, s, targets, p);
      REQUIRE(g.size() == targets.size());
      for (size_t k = 0; k < targets.size(); ++k) CHECK(g[k] == full[targets[k]]);
    }
    const std::vector<double> g = pfc::distances_to_targets(solver, mesh, s, targets);
    for (size_t k = 0; k < targets.size(); ++k) CHECK(g[k] == full[targets[k]]);
  }
}

TEST_CASE("target distances: the source is 0, another component unreachable, bad ids refused",
          "[geodesic]") {
  const Mesh mesh = two_spheres();
  const pfc::GeodesicSolver solver(mesh);
  const int half = solver.n_vertices() / 2;
  pfc::TargetDistanceParams p;
  p.first_limit = 0.1;
  p.max_limited = 3;  // then the full field
  const std::vector<double> g = pfc::distances_to_targets(solver, 0, {0, 5, half + 5}, p);
  const std::vector<double> full = solver.distances({0});
  CHECK(g[0] == 0.0);
  CHECK(g[1] == full[5]);
  CHECK(g[2] == pfc::kUnreachable);
  CHECK(pfc::distances_to_targets(solver, mesh, 3, {3, 3}) == std::vector<double>{0.0, 0.0});
  CHECK_THROWS_AS(pfc::distances_to_targets(solver, 0, {2 * half}), pfc::Error);
  CHECK_THROWS_AS(pfc::distances_to_targets(solver, -1, {0}), pfc::Error);
}
