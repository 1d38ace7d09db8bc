// Tests of common/geometry/proxy.h: the coarse mesh for geodesics on big meshes.
#include <algorithm>
#include <cmath>
#include <numeric>

#include <catch2/catch.hpp>

#include "synthetic/degrade.h"
#include "matching/features.h"
#include "core/error.h"
#include "geometry/geodesic.h"
#include "geometry/proxy.h"
#include "synthetic/shape.h"

namespace {

// Checks what every proxy must satisfy, whatever the mesh.
void check_proxy(const pfc::Mesh& mesh, const pfc::GeodesicProxy& p, int target) {
  const int n = static_cast<int>(mesh.n_vertices());
  const int m = static_cast<int>(p.mesh.n_vertices());
  CHECK(m <= target);
  CHECK(m >= target * 9 / 10);  // it gets there, not far below
  REQUIRE(p.kept.size() == static_cast<size_t>(m));
  REQUIRE(p.represent.size() == static_cast<size_t>(n));
  CHECK(std::is_sorted(p.kept.begin(), p.kept.end()));
  for (int i = 0; i < m; ++i) {
    REQUIRE(p.kept[i] >= 0);
    REQUIRE(p.kept[i] < n);
    // Proxy vertices are input vertices at their exact positions, standing for themselves.
    CHECK(p.mesh.point(pfc::Mesh::VertexHandle(i)) == mesh.point(pfc::Mesh::VertexHandle(p.kept[i])));
    CHECK(p.represent[p.kept[i]] == i);
  }
  for (int v : p.represent) {
    REQUIRE(v >= 0);
    REQUIRE(v < m);
  }
  // The topology is kept.
  CHECK(pfc::euler_characteristic(p.mesh) == pfc::euler_characteristic(mesh));
  for (auto f : p.mesh.faces()) CHECK(p.mesh.calc_face_area(f) > 0);
  // No edge longer than twice the target edge length.
  double longest = 0;
  for (auto e : p.mesh.edges()) longest = std::max(longest, p.mesh.calc_edge_length(e));
  CHECK(longest <= 2 * p.target_edge * (1 + 1e-12));
}

}  // namespace

TEST_CASE("proxy: a sphere of 40962 vertices to 10000 keeps topology, positions and distances", "[proxy]") {
  const pfc::Mesh mesh = pfc::make_icosphere(1.0, 6);
  const pfc::GeodesicProxy p = pfc::make_geodesic_proxy(mesh, 10000);
  check_proxy(mesh, p, 10000);
  // Every input vertex is represented by a proxy vertex nearby (within about one proxy edge).
  double far_rep = 0;
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    const double d = (mesh.point(pfc::Mesh::VertexHandle(v)) -
                      p.mesh.point(pfc::Mesh::VertexHandle(p.represent[v]))).norm();
    far_rep = std::max(far_rep, d);
  }
  CHECK(far_rep <= 1.2 * p.target_edge);
  // Distances on the proxy between represented points against the exact
  // great-circle distances on the unit sphere.
  const pfc::GeodesicSolver solver(p.mesh);
  double sum = 0, worst = 0, far_worst = 0;
  int count = 0;
  for (int src : {0, 5000, 20000}) {
    const auto d = solver.distances({p.represent[src]});
    const auto ps = mesh.point(pfc::Mesh::VertexHandle(src)).normalized();
    for (int v = 0; v < static_cast<int>(mesh.n_vertices()); v += 13) {
      const auto pv = mesh.point(pfc::Mesh::VertexHandle(v)).normalized();
      const double exact = std::acos(std::clamp(OpenMesh::dot(ps, pv), -1.0, 1.0));
      if (exact < 0.3) continue;  // far from the source: the representative's offset is relative
      const double err = std::abs(d[p.represent[v]] - exact) / exact;
      sum += err;
      worst = std::max(worst, err);
      if (exact > 1.0) far_worst = std::max(far_worst, err);
      ++count;
    }
  }
  // Through representatives the error is mostly their offsets (up to about
  // one proxy edge, 0.036 here, at each end): a few percent at 0.3, less farther.
  INFO("mean " << sum / count << " worst " << worst << " worst beyond 1.0 " << far_worst);
  CHECK(sum / count < 0.02);
  CHECK(worst < 0.25);
  CHECK(far_worst < 0.08);
  // Between proxy vertices themselves, fast marching on the proxy is as
  // good as on a regular mesh of its size.
  double own_sum = 0, own_worst = 0;
  int own_count = 0;
  for (int src : {0, 100, 2000}) {
    const auto d = solver.distances({src});
    const auto ps = p.mesh.point(pfc::Mesh::VertexHandle(src)).normalized();
    for (int v = 0; v < static_cast<int>(p.mesh.n_vertices()); ++v) {
      const auto pv = p.mesh.point(pfc::Mesh::VertexHandle(v)).normalized();
      const double exact = std::acos(std::clamp(OpenMesh::dot(ps, pv), -1.0, 1.0));
      if (exact < 0.3) continue;
      const double err = std::abs(d[v] - exact) / exact;
      own_sum += err;
      own_worst = std::max(own_worst, err);
      ++own_count;
    }
  }
  INFO("between proxy vertices: mean " << own_sum / own_count << " worst " << own_worst);
  CHECK(own_sum / own_count < 0.003);
  CHECK(own_worst < 0.015);
}

TEST_CASE("proxy: a torus and a flat grid with a boundary", "[proxy]") {
  SECTION("torus (genus 1)") {
    const pfc::Mesh mesh = pfc::make_torus(2.0, 0.7, 160, 60);
    check_proxy(mesh, pfc::make_geodesic_proxy(mesh, 2000), 2000);
  }
  SECTION("grid: the boundary stays where it is") {
    const pfc::Mesh mesh = pfc::make_grid(1.0, 120);
    const pfc::GeodesicProxy p = pfc::make_geodesic_proxy(mesh, 1500);
    check_proxy(mesh, p, 1500);
    double area = 0;
    for (auto f : p.mesh.faces()) area += p.mesh.calc_face_area(f);
    CHECK(area == Approx(1.0).epsilon(1e-9));  // a flat square keeps its area exactly
  }
}

TEST_CASE("proxy: a mesh at or below the target is copied; bad targets are refused", "[proxy]") {
  const pfc::Mesh mesh = pfc::make_icosphere(1.0, 3);
  const pfc::GeodesicProxy p = pfc::make_geodesic_proxy(mesh, 10000);
  CHECK(p.mesh.n_vertices() == mesh.n_vertices());
  CHECK(p.mesh.n_faces() == mesh.n_faces());
  std::vector<int> ids(mesh.n_vertices());
  std::iota(ids.begin(), ids.end(), 0);
  CHECK(p.kept == ids);
  CHECK(p.represent == ids);
  CHECK_THROWS_AS(pfc::make_geodesic_proxy(mesh, 3), pfc::Error);
  // Deterministic.
  const pfc::Mesh big = pfc::make_icosphere(1.0, 5);
  const auto a = pfc::make_geodesic_proxy(big, 1000), b = pfc::make_geodesic_proxy(big, 1000);
  CHECK(a.kept == b.kept);
  CHECK(a.represent == b.represent);
}

TEST_CASE("proxy: feature vectors on a proxy are close to those on the mesh", "[proxy]") {
  const pfc::Mesh mesh = pfc::make_creature(1, 5);
  const int n = static_cast<int>(mesh.n_vertices());
  const pfc::GeodesicProxy p = pfc::make_geodesic_proxy(mesh, n / 4);
  std::vector<int> features, samples;
  for (int k = 0; k < 12; ++k) features.push_back((k * 7919) % n);
  for (int k = 0; k < 200; ++k) samples.push_back((k * 104729 + 17) % n);
  const pfc::DescriptorResult full = pfc::compute_descriptors(pfc::GeodesicSolver(mesh), mesh, features, samples);
  auto rep = [&](std::vector<int> ids) {
    for (int& v : ids) v = p.represent[v];
    return ids;
  };
  pfc::DescriptorParams params;
  params.scale = pfc::descriptor_scale(mesh);
  const pfc::DescriptorResult coarse =
      pfc::compute_descriptors(pfc::GeodesicSolver(p.mesh), p.mesh, rep(features), rep(samples), params);
  CHECK(coarse.scale == full.scale);
  double worst = 0, mean = 0;
  for (size_t i = 0; i < features.size(); ++i)
    for (size_t k = 0; k < samples.size(); ++k) {
      const double diff = std::abs(coarse.vectors[i][k] - full.vectors[i][k]);
      worst = std::max(worst, diff);
      mean += diff / static_cast<double>(features.size() * samples.size());
    }
  // f = 1 / (1 + g / s) is in (0, 1]; a quarter of the vertices is a much
  // coarser proxy than pfc-features makes (50,000 vertices by default).
  INFO("feature-vector difference: mean " << mean << ", largest " << worst);
  CHECK(mean < 0.003);
  CHECK(worst < 0.02);
  double rel = 0;
  int count = 0;
  for (size_t i = 0; i < features.size(); ++i)
    for (size_t j = 0; j < features.size(); ++j) {
      if (full.geodesics[i][j] < 0.1 * full.scale) continue;
      rel += std::abs(coarse.geodesics[i][j] - full.geodesics[i][j]) / full.geodesics[i][j];
      ++count;
    }
  CHECK(rel / count < 0.02);
}

TEST_CASE("proxy: rebuilt from its parts (as pfc-features reads it from pfc-sample) it is the same; bad parts are refused", "[proxy]") {
  const pfc::Mesh mesh = pfc::make_creature(2, 5);
  const pfc::GeodesicProxy p = pfc::make_geodesic_proxy(mesh, static_cast<int>(mesh.n_vertices()) / 5);
  std::vector<std::array<int, 3>> faces;
  for (auto f : p.mesh.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : p.mesh.fv_range(f)) t[k++] = v.idx();
    faces.push_back(t);
  }
  const pfc::GeodesicProxy q = pfc::proxy_from_parts(mesh, p.kept, faces);
  CHECK(q.kept == p.kept);
  CHECK(q.represent == p.represent);
  CHECK(q.mesh.n_faces() == p.mesh.n_faces());

  auto kept = p.kept;
  kept.back() = static_cast<int>(mesh.n_vertices());  // out of range
  CHECK_THROWS_WITH(pfc::proxy_from_parts(mesh, kept, faces), Catch::Contains("increasing input vertex id"));
  kept = p.kept;
  std::swap(kept[0], kept[1]);  // not increasing
  CHECK_THROWS_AS(pfc::proxy_from_parts(mesh, kept, faces), pfc::Error);
  auto bad = faces;
  bad[3][1] = static_cast<int>(p.kept.size());
  CHECK_THROWS_WITH(pfc::proxy_from_parts(mesh, p.kept, bad), Catch::Contains("outside"));
  bad = faces;
  bad.push_back(faces[0]);  // the same face twice: non-manifold
  CHECK_THROWS_WITH(pfc::proxy_from_parts(mesh, p.kept, bad), Catch::Contains("non-manifold"));
}
