// Tests of common/matching/verification.h: the leave-one-out check keeps a correct set
// whole and drops planted wrong pairs, and only those.
#include <algorithm>
#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "matching/verification.h"

namespace {

using T = pfc::FeatureType;

// Euclidean distances of random points in a 10 x 10 square (a flat surface).
Eigen::MatrixXd plane_distances(const std::vector<Eigen::Vector2d>& p) {
  const int n = static_cast<int>(p.size());
  Eigen::MatrixXd g(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) g(i, j) = (p[i] - p[j]).norm();
  return g;
}

struct Scene {
  Eigen::MatrixXd geo_a, geo_b;
  std::vector<T> types_a, types_b;
  std::vector<pfc::FeaturePair> truth;  // pair k = (k, perm[k])
};

// S̃ = S with its points permuted and slightly perturbed (a near-isometry).
Scene make_scene(int n, std::mt19937& rng, double jitter) {
  std::uniform_real_distribution<double> uni(0.0, 10.0);
  std::normal_distribution<double> noise(0.0, jitter);
  std::vector<Eigen::Vector2d> a(n);
  for (auto& p : a) p = {uni(rng), uni(rng)};
  std::vector<int> perm(n);
  for (int i = 0; i < n; ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<Eigen::Vector2d> b(n);
  for (int i = 0; i < n; ++i) b[perm[i]] = a[i] + Eigen::Vector2d(noise(rng), noise(rng));
  Scene s;
  s.geo_a = plane_distances(a);
  s.geo_b = plane_distances(b);
  s.types_a.assign(n, T::Max);
  s.types_b.assign(n, T::Max);
  for (int i = 0; i < n; ++i) s.truth.push_back({i, perm[i]});
  return s;
}

}  // namespace

TEST_CASE("verification: a correct set stays whole", "[verification]") {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const Scene s = make_scene(30, rng, 0.02);
    const pfc::VerificationResult r =
        pfc::verify_correspondences(s.truth, s.geo_a, s.geo_b, s.types_a, s.types_b, 10.0, 10.0);
    CHECK(r.removed.empty());
    CHECK(r.kept.size() == s.truth.size());
    CHECK_FALSE(r.floor_reached);
  }
}

TEST_CASE("verification: planted wrong pairs are removed, the right ones kept", "[verification]") {
  std::mt19937 rng(11);
  int planted_total = 0, removed_right = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Scene s = make_scene(30, rng, 0.02);
    std::vector<pfc::FeaturePair> pairs;
    // The first 24 points matched right; 3 more matched to the partners of 3
    // points that are not in the set (far from their own partners).
    for (int i = 0; i < 24; ++i) pairs.push_back(s.truth[i]);
    std::vector<int> wrong;
    for (int k = 0; k < 3; ++k) {
      const int x = 24 + k, y_of = 27 + k;  // x matched to the partner of y_of
      if (s.geo_a(x, y_of) < 1.0) continue;  // planted pair must really be wrong
      wrong.push_back(static_cast<int>(pairs.size()));
      pairs.push_back({x, s.truth[y_of].b});
    }
    planted_total += static_cast<int>(wrong.size());
    const pfc::VerificationResult r =
        pfc::verify_correspondences(pairs, s.geo_a, s.geo_b, s.types_a, s.types_b, 10.0, 10.0);
    for (int w : wrong) CHECK(std::find(r.removed.begin(), r.removed.end(), w) != r.removed.end());
    for (int i : r.removed)
      if (i < 24) ++removed_right;
    CHECK(r.kept.size() + r.removed.size() == pairs.size());
    CHECK(std::is_sorted(r.kept.begin(), r.kept.end()));
    CHECK(r.removed_ratio.size() == r.removed.size());
    for (double q : r.removed_ratio) CHECK(q > 1.0);
    CHECK_FALSE(r.floor_reached);  // stopped because the rest agree, far above the floor
  }
  CHECK(planted_total > 30);
  CHECK(removed_right == 0);
}

TEST_CASE("verification: min_pairs, disabled, types and bad input", "[verification]") {
  std::mt19937 rng(3);
  const Scene s = make_scene(12, rng, 0.0);
  // Every pair wrong (a cyclic shift of the truth): never below min_pairs.
  std::vector<pfc::FeaturePair> shifted;
  for (int i = 0; i < 12; ++i) shifted.push_back({i, s.truth[(i + 1) % 12].b});
  pfc::VerificationParams p;
  p.min_pairs = 5;
  const pfc::VerificationResult r =
      pfc::verify_correspondences(shifted, s.geo_a, s.geo_b, s.types_a, s.types_b, 10.0, 10.0, p);
  CHECK(r.kept.size() == 5);
  CHECK(r.floor_reached);  // the five left still contradict each other
  p.enabled = false;
  const pfc::VerificationResult off =
      pfc::verify_correspondences(shifted, s.geo_a, s.geo_b, s.types_a, s.types_b, 10.0, 10.0, p);
  CHECK(off.kept.size() == 12);
  CHECK(off.removed.empty());
  // With no alternative of the same type, nothing contradicts a pair.
  std::vector<T> ta(12, T::Max), tb(12, T::Min);
  for (int i = 0; i < 12; ++i) ta[i] = tb[s.truth[i].b] = (i % 2 ? T::Max : T::Min);
  std::vector<T> lonely_a = ta, lonely_b = tb;
  p.enabled = true;
  p.min_pairs = 2;
  const pfc::VerificationResult typed =
      pfc::verify_correspondences(s.truth, s.geo_a, s.geo_b, lonely_a, lonely_b, 10.0, 10.0, p);
  CHECK(typed.removed.empty());
  CHECK_THROWS_AS(pfc::verify_correspondences({{0, 99}}, s.geo_a, s.geo_b, ta, tb, 10.0, 10.0),
                  pfc::Error);
  CHECK_THROWS_AS(pfc::verify_correspondences(s.truth, s.geo_a, s.geo_b, ta, tb, 0.0, 10.0),
                  pfc::Error);
}
