// Tests of common/matching/orientation_result.h on a generated surface with a
// known mirror symmetry: an ellipsoid with three different semi-axes (an
// icosphere scaled per axis, so the plane x = 0 maps vertices onto vertices).
// Side b is the same surface; the identity is a direct map, the reflection
// (x, y, z) -> (-x, y, z) a mirrored one.
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

#include "geometry/geodesic.h"
#include "geometry/sample.h"
#include "matching/features.h"
#include "matching/orientation_result.h"
#include "synthetic/shape.h"

namespace {

// The vertex nearest to p.
int nearest_vertex(const pfc::Mesh& mesh, const OpenMesh::Vec3d& p) {
  int best = -1;
  double lo = 1e300;
  for (auto vh : mesh.vertices()) {
    const double d = (mesh.point(vh) - p).sqrnorm();
    if (d < lo) {
      lo = d;
      best = vh.idx();
    }
  }
  return best;
}

pfc::FeatureSide side_of(const pfc::Mesh& mesh, const pfc::GeodesicSolver& solver,
                         const std::vector<int>& vertices, const std::vector<int>& samples) {
  pfc::DescriptorParams params;
  params.observers = 64;
  const pfc::DescriptorResult d = pfc::compute_descriptors(solver, mesh, vertices, samples, params);
  pfc::FeatureSide s;
  s.scale = d.scale;
  const int n = static_cast<int>(vertices.size()), m = static_cast<int>(d.observer_distances[0].size());
  s.geodesics.resize(n, n);
  s.bearings.resize(n, n);
  s.observer_distances.resize(n, m);
  s.observer_bearings.resize(n, m);
  for (int i = 0; i < n; ++i) {
    s.features.push_back({vertices[i], pfc::FeatureType::Max, 0.0, 1.0});
    for (int j = 0; j < n; ++j) {
      s.geodesics(i, j) = d.geodesics[i][j];
      s.bearings(i, j) = d.bearings[i][j];
    }
    for (int k = 0; k < m; ++k) {
      s.observer_distances(i, k) = d.observer_distances[i][k];
      s.observer_bearings(i, k) = d.observer_bearings[i][k];
    }
  }
  return s;
}

struct World {
  pfc::Mesh mesh = pfc::make_ellipsoid(1.6, 1.0, 0.6, 3);
  std::vector<int> features;  // X = X~: vertices off the mirror plane, then their mirror images
  int n = 0;                  // features[i + n] is the mirror image of features[i]
  pfc::FeatureSide side;

  World() {
    const pfc::GeodesicSolver solver(mesh);
    const std::vector<int> fps = pfc::farthest_point_samples(solver, mesh, {200}).samples;
    // Points well off the plane x = 0 (|x| > 0.3 of the 1.6 semi-axis), spread by the FPS order.
    for (int v : fps) {
      const OpenMesh::Vec3d p = mesh.point(pfc::Mesh::VertexHandle(v));
      if (p[0] < 0.3 * 1.6) continue;
      features.push_back(v);
      if (features.size() == 14) break;
    }
    n = static_cast<int>(features.size());
    for (int i = 0; i < n; ++i) {
      OpenMesh::Vec3d p = mesh.point(pfc::Mesh::VertexHandle(features[i]));
      p[0] = -p[0];
      features.push_back(nearest_vertex(mesh, p));
    }
    side = side_of(mesh, solver, features, fps);
  }
};

const World& world() {
  static const World w;
  return w;
}

}  // namespace

TEST_CASE("orientation result: a direct result mixed with mirrored pairs keeps direct and drops them",
          "[orientation]") {
  const World& w = world();
  REQUIRE(w.n == 14);
  // Σ: 14 pairs, the identity on 11 features and 3 of them sent to their mirror images.
  const std::vector<int> mirrored{2, 6, 11};
  std::vector<pfc::FeaturePair> pairs;
  for (int i = 0; i < w.n; ++i) {
    const bool m = std::find(mirrored.begin(), mirrored.end(), i) != mirrored.end();
    pairs.push_back({i, m ? i + w.n : i});
  }
  const pfc::ResultOrientation r =
      pfc::resolve_orientation(pairs, w.side, w.side, pfc::OrientationParams{}, pfc::ResultOrientationParams{});
  CHECK(r.judged);
  CHECK(r.kept == pfc::Orientation::Direct);
  CHECK(r.score > 0);
  CHECK(r.margin > 0);
  CHECK(r.direct.bad < r.mirrored.bad);
  std::vector<int> dropped = r.dropped;
  std::sort(dropped.begin(), dropped.end());
  CHECK(dropped == mirrored);
  CHECK(r.kept_pairs.size() == pairs.size() - mirrored.size());
  REQUIRE(r.dropped_bad.size() == r.dropped.size());
  for (double f : r.dropped_bad) CHECK(f > pfc::ResultOrientationParams{}.max_bad);

  // The record names the orientation and the dropped pairs with their vertices.
  std::vector<pfc::MatchPair> mp;
  for (const pfc::FeaturePair& p : pairs) mp.push_back({p, 0.0, pfc::PairOrigin::Completion, -1});
  const pfc::json j = pfc::to_json(r, mp, w.side, w.side);
  CHECK(j["kept"] == "direct");
  CHECK(j["mixed"] == true);
  REQUIRE(j["dropped"].size() == mirrored.size());
  for (const auto& d : j["dropped"]) {
    CHECK(d["b"].get<int>() == d["a"].get<int>() + w.n);
    CHECK(d["vertex_b"].get<int>() == w.features[d["b"].get<int>()]);
  }
  CHECK(j["triple_votes"]["agree"].get<int>() == r.triples.agree);
  CHECK(j["observer_views"]["mirrored"]["bad"].get<int>() == r.mirrored.bad);
}

TEST_CASE("orientation result: a wholly mirrored result is kept mirrored, a direct one direct, nothing dropped",
          "[orientation]") {
  const World& w = world();
  std::vector<pfc::FeaturePair> direct, mirror;
  for (int i = 0; i < w.n; ++i) {
    direct.push_back({i, i});
    mirror.push_back({i, i + w.n});
  }
  const pfc::ResultOrientation d =
      pfc::resolve_orientation(direct, w.side, w.side, pfc::OrientationParams{}, pfc::ResultOrientationParams{});
  CHECK(d.kept == pfc::Orientation::Direct);
  CHECK(d.dropped.empty());
  CHECK(d.triples.disagree == 0);
  const pfc::ResultOrientation m =
      pfc::resolve_orientation(mirror, w.side, w.side, pfc::OrientationParams{}, pfc::ResultOrientationParams{});
  CHECK(m.kept == pfc::Orientation::Mirrored);
  CHECK(m.score < 0);
  CHECK(m.dropped.empty());
  CHECK(m.mirrored.bad < m.direct.bad);
  // A mirrored result with 3 direct pairs: the direct minority is dropped.
  std::vector<pfc::FeaturePair> mixed = mirror;
  for (int i : {1, 5, 9}) mixed[i] = {i, i};
  const pfc::ResultOrientation x =
      pfc::resolve_orientation(mixed, w.side, w.side, pfc::OrientationParams{}, pfc::ResultOrientationParams{});
  CHECK(x.kept == pfc::Orientation::Mirrored);
  std::vector<int> dropped = x.dropped;
  std::sort(dropped.begin(), dropped.end());
  CHECK(dropped == std::vector<int>{1, 5, 9});
}

TEST_CASE("orientation result: disabled, it judges nothing and keeps every pair", "[orientation]") {
  const World& w = world();
  std::vector<pfc::FeaturePair> pairs{{0, 0}, {1, 1 + w.n}, {2, 2}, {3, 3}, {4, 4}};
  pfc::ResultOrientationParams off;
  off.enabled = false;
  const pfc::ResultOrientation r = pfc::resolve_orientation(pairs, w.side, w.side, pfc::OrientationParams{}, off);
  CHECK_FALSE(r.judged);
  CHECK(r.dropped.empty());
  CHECK(r.kept_pairs.size() == pairs.size());
}
