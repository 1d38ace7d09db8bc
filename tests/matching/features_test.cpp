// Tests of common/descriptors: invariance, determinism, shapes and values.
#include <algorithm>
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

#include "matching/features.h"
#include "core/error.h"
#include "geometry/geodesic.h"
#include "core/mesh.h"
#include "geometry/sample.h"

namespace {

using pfc::Mesh;

// A closed bumpy torus (major radius 2, minor 0.7 with a ripple), nu x nv quads split in two.
Mesh bumpy_torus(int nu, int nv) {
  Mesh mesh;
  std::vector<Mesh::VertexHandle> vh;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      const double r = 0.7 + 0.08 * std::sin(3 * u) * std::cos(2 * v) + 0.05 * std::sin(u);
      vh.push_back(mesh.add_vertex(
          Mesh::Point((2 + r * std::cos(v)) * std::cos(u), (2 + r * std::cos(v)) * std::sin(u), r * std::sin(v))));
    }
  auto id = [&](int i, int j) { return vh[((i + nu) % nu) * nv + (j + nv) % nv]; };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      mesh.add_face(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      mesh.add_face(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return mesh;
}

// `mesh` rotated about an oblique axis, scaled by `scale` and translated.
Mesh moved(const Mesh& mesh, double scale) {
  Mesh out = mesh;
  const double a = 0.7, ca = std::cos(a), sa = std::sin(a);
  const Mesh::Point k = Mesh::Point(1, 2, 3).normalized();
  for (auto v : out.vertices()) {
    const Mesh::Point p = mesh.point(v);
    // Rodrigues' rotation by angle a about k.
    const Mesh::Point rp = p * ca + (k % p) * sa + k * (OpenMesh::dot(k, p) * (1 - ca));
    out.set_point(v, rp * scale + Mesh::Point(10, -4, 7));
  }
  return out;
}

const std::vector<int> kFeatures = {0, 17, 333, 901, 1200, 1500};

}  // namespace

TEST_CASE("descriptors: shapes, order and values on a torus") {
  const Mesh mesh = bumpy_torus(60, 30);
  const pfc::GeodesicSolver solver(mesh);
  const auto samples = pfc::farthest_point_samples(solver, mesh, {80}).samples;
  const auto d = pfc::compute_descriptors(solver, mesh, kFeatures, samples);
  CHECK(d.scale == Approx(pfc::descriptor_scale(mesh)));
  CHECK(d.scale == Approx(std::sqrt(4 * M_PI * M_PI * 2 * 0.7)).epsilon(0.03));  // torus area 4 pi^2 R r
  REQUIRE(d.vectors.size() == kFeatures.size());
  REQUIRE(d.geodesics.size() == kFeatures.size());
  for (size_t i = 0; i < kFeatures.size(); ++i) {
    REQUIRE(d.vectors[i].size() == samples.size());
    CHECK(std::is_sorted(d.vectors[i].begin(), d.vectors[i].end()));
    CHECK(d.vectors[i].front() > 0);
    CHECK(d.vectors[i].back() <= 1);
    REQUIRE(d.geodesics[i].size() == kFeatures.size());
    CHECK(d.geodesics[i][i] == 0);
    const auto field = solver.distances({kFeatures[i]});
    // The largest entry is the nearest sample.
    double nearest = pfc::kUnreachable;
    for (int s : samples) nearest = std::min(nearest, field[s]);
    CHECK(d.vectors[i].back() == Approx(1 / (1 + nearest / d.scale)));
    for (size_t j = 0; j < kFeatures.size(); ++j) {
      CHECK(d.geodesics[i][j] == d.geodesics[j][i]);
      if (i != j) CHECK(d.geodesics[i][j] == Approx(field[kFeatures[j]]).epsilon(0.01));
    }
  }
  CHECK_THROWS_AS(pfc::compute_descriptors(solver, mesh, {-1}, samples), pfc::Error);
  CHECK_THROWS_AS(pfc::compute_descriptors(solver, mesh, {0}, {100000}), pfc::Error);
}

TEST_CASE("descriptors: invariant to rigid motion and uniform scaling") {
  const Mesh a = bumpy_torus(60, 30);
  const double scale = 3.7;
  const Mesh b = moved(a, scale);
  const pfc::GeodesicSolver sa(a), sb(b);
  const auto ya = pfc::farthest_point_samples(sa, a, {80}).samples;
  const auto yb = pfc::farthest_point_samples(sb, b, {80}).samples;
  CHECK(ya == yb);  // the sampling itself is invariant
  const auto da = pfc::compute_descriptors(sa, a, kFeatures, ya);
  const auto db = pfc::compute_descriptors(sb, b, kFeatures, ya);
  CHECK(db.scale == Approx(scale * da.scale).epsilon(1e-9));
  for (size_t i = 0; i < kFeatures.size(); ++i) {
    for (size_t k = 0; k < ya.size(); ++k)
      CHECK(db.vectors[i][k] == Approx(da.vectors[i][k]).epsilon(1e-6));
    for (size_t j = 0; j < kFeatures.size(); ++j)
      CHECK(db.geodesics[i][j] == Approx(scale * da.geodesics[i][j]).epsilon(1e-6).margin(1e-9));
  }
}

TEST_CASE("descriptors: results do not depend on the number of threads") {
  const Mesh mesh = bumpy_torus(40, 20);
  const pfc::GeodesicSolver solver(mesh);
  const auto samples = pfc::farthest_point_samples(solver, mesh, {50}).samples;
  std::vector<int> features;
  for (int v = 0; v < 800; v += 37) features.push_back(v);
  const auto one = pfc::compute_descriptors(solver, mesh, features, samples, {1});
  for (int threads : {2, 3, 0}) {
    const auto many = pfc::compute_descriptors(solver, mesh, features, samples, {threads});
    CHECK(many.vectors == one.vectors);
    CHECK(many.geodesics == one.geodesics);
  }
}

TEST_CASE("descriptors: samples on another component weigh zero") {
  Mesh mesh = bumpy_torus(30, 15);
  const Mesh other = moved(bumpy_torus(30, 15), 1.0);
  const int offset = static_cast<int>(mesh.n_vertices());
  std::vector<Mesh::VertexHandle> vh;
  for (auto v : other.vertices()) vh.push_back(mesh.add_vertex(other.point(v) + Mesh::Point(20, 0, 0)));
  for (auto f : other.faces()) {
    std::vector<Mesh::VertexHandle> fv;
    for (auto v : other.fv_range(f)) fv.push_back(vh[v.idx()]);
    mesh.add_face(fv);
  }
  const pfc::GeodesicSolver solver(mesh);
  const auto d = pfc::compute_descriptors(solver, mesh, {0, offset + 5}, {1, 2, offset, offset + 9});
  CHECK(d.vectors[0][0] == 0);
  CHECK(d.vectors[0][1] == 0);
  CHECK(d.vectors[0][2] > 0);
  CHECK(d.geodesics[0][1] == pfc::kUnreachable);
  CHECK(d.geodesics[1][1] == 0);
}

TEST_CASE("descriptors: observers are the first samples, with their distances and bearings") {
  const Mesh a = bumpy_torus(60, 30);
  const Mesh b = moved(a, 2.0);
  const pfc::GeodesicSolver sa(a), sb(b);
  const auto samples = pfc::farthest_point_samples(sa, a, {40}).samples;
  pfc::DescriptorParams params;
  params.observers = 25;
  const auto da = pfc::compute_descriptors(sa, a, kFeatures, samples, params);
  const auto db = pfc::compute_descriptors(sb, b, kFeatures, samples, params);
  REQUIRE(da.observer_distances.size() == kFeatures.size());
  REQUIRE(da.observer_bearings.size() == kFeatures.size());
  for (size_t i = 0; i < kFeatures.size(); ++i) {
    REQUIRE(da.observer_distances[i].size() == 25);
    REQUIRE(da.observer_bearings[i].size() == 25);
    const auto field = sa.distances({kFeatures[i]});
    for (int k = 0; k < 25; ++k) CHECK(da.observer_distances[i][k] == field[samples[k]]);
  }
  // Bearing differences at an observer are intrinsic: a rigid motion and
  // scaling keeps them (the frames themselves may differ).
  int compared = 0;
  for (int k = 0; k < 25; ++k)
    for (size_t i = 0; i < kFeatures.size(); ++i)
      for (size_t j = i + 1; j < kFeatures.size(); ++j) {
        const double ai = da.observer_bearings[i][k], aj = da.observer_bearings[j][k];
        const double bi = db.observer_bearings[i][k], bj = db.observer_bearings[j][k];
        if (ai == pfc::kUnreachable || aj == pfc::kUnreachable) continue;
        const double d = std::remainder((bi - bj) - (ai - aj), 2 * M_PI);
        CHECK(std::abs(d) < 1e-6);
        ++compared;
      }
  CHECK(compared > 300);
  // More observers than samples: all samples; none: empty rows.
  params.observers = 1000;
  CHECK(pfc::compute_descriptors(sa, a, kFeatures, samples, params).observer_bearings[0].size() ==
        samples.size());
  params.observers = 0;
  CHECK(pfc::compute_descriptors(sa, a, kFeatures, samples, params).observer_distances[0].empty());
}
