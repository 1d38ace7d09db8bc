// Tests of common/matching/kernel.h: the spectral kernel Σ2 on synthetic correspondences.
#include <algorithm>
#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "matching/kernel.h"

namespace {

using Vec3 = Eigen::Vector3d;

// `n` random unit vectors at least `min_angle` radians apart.
std::vector<Vec3> sphere_points(int n, double min_angle, std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Vec3> pts;
  while (static_cast<int>(pts.size()) < n) {
    Vec3 p(normal(rng), normal(rng), normal(rng));
    p.normalize();
    bool ok = true;
    for (const Vec3& q : pts)
      if (std::acos(std::clamp(p.dot(q), -1.0, 1.0)) < min_angle) ok = false;
    if (ok) pts.push_back(p);
  }
  return pts;
}

// Great-circle distances on a sphere of radius `r` (n x n).
Eigen::MatrixXd great_circle(const std::vector<Vec3>& pts, double r) {
  const int n = static_cast<int>(pts.size());
  Eigen::MatrixXd d(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) d(i, j) = r * std::acos(std::clamp(pts[i].dot(pts[j]), -1.0, 1.0));
  return d;
}

// Each point moved by a random tangent step of at most `eps` radians.
std::vector<Vec3> jitter(const std::vector<Vec3>& pts, double eps, std::mt19937& rng) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<Vec3> out;
  for (const Vec3& p : pts) {
    Vec3 t(uni(rng), uni(rng), uni(rng));
    t -= t.dot(p) * p;
    if (t.norm() > 0) t *= eps * std::abs(uni(rng)) / t.norm();
    out.push_back((p + t).normalized());
  }
  return out;
}

void check_invariant(const std::vector<pfc::FeaturePair>& pairs, const Eigen::MatrixXd& ga,
                     const Eigen::MatrixXd& gb, const pfc::KernelResult& res, double tau) {
  for (size_t x = 0; x < res.accepted.size(); ++x)
    for (size_t y = x + 1; y < res.accepted.size(); ++y) {
      const pfc::FeaturePair& p = pairs[res.accepted[x]];
      const pfc::FeaturePair& q = pairs[res.accepted[y]];
      CHECK(p.a != q.a);
      CHECK(p.b != q.b);
      CHECK(pfc::pair_consistency(ga(p.a, q.a), gb(p.b, q.b)) >= tau);
    }
  // Greedy maximality: each rejected pair conflicts with an accepted one.
  for (int r : res.rejected) {
    bool conflict = false;
    for (int k : res.accepted) {
      const pfc::FeaturePair& p = pairs[r];
      const pfc::FeaturePair& q = pairs[k];
      if (p.a == q.a || p.b == q.b || pfc::pair_consistency(ga(p.a, q.a), gb(p.b, q.b)) < tau)
        conflict = true;
    }
    CHECK(conflict);
  }
  CHECK(res.accepted.size() + res.rejected.size() == pairs.size());
}

}  // namespace

TEST_CASE("kernel: pair consistency is the smaller distance ratio", "[kernel]") {
  CHECK(pfc::pair_consistency(2.0, 4.0) == Approx(0.5));
  CHECK(pfc::pair_consistency(4.0, 2.0) == Approx(0.5));
  CHECK(pfc::pair_consistency(3.0, 3.0) == 1.0);
  CHECK(pfc::pair_consistency(0.0, 0.0) == 1.0);
  CHECK(pfc::pair_consistency(0.0, 1.0) == 0.0);
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(pfc::pair_consistency(inf, inf) == 1.0);
  CHECK(pfc::pair_consistency(inf, 1.0) == 0.0);
}

TEST_CASE("kernel: recovers the inliers among planted outliers on a sphere", "[kernel]") {
  std::mt19937 rng(2024);
  const int n_in = 15, n_out = 6, n = n_in + n_out;
  const std::vector<Vec3> pts = sphere_points(n, 0.35, rng);
  // S: unit sphere. S̃: the same points jittered by <= 0.01 rad on a sphere
  // of radius 1.02 (a near-isometry: every ratio stays within ~[0.87, 1.15]).
  const Eigen::MatrixXd ga = great_circle(pts, 1.0);
  const Eigen::MatrixXd gb = great_circle(jitter(pts, 0.01, rng), 1.02);
  std::vector<pfc::FeaturePair> pairs;
  for (int k = 0; k < n_in; ++k) pairs.push_back({k, k});
  // Outliers: a cyclic shift among the last n_out points (no fixed point).
  for (int k = 0; k < n_out; ++k) pairs.push_back({n_in + k, n_in + (k + 1) % n_out});
  std::shuffle(pairs.begin(), pairs.end(), rng);

  for (pfc::KernelWeight w : {pfc::KernelWeight::Ratio, pfc::KernelWeight::Linear}) {
    pfc::KernelParams params;
    params.tau = 0.8;
    params.weight = w;
    const pfc::KernelResult res = pfc::extract_kernel(pairs, ga, gb, params);
    INFO("weight " << pfc::to_string(w));
    check_invariant(pairs, ga, gb, res, params.tau);
    std::vector<int> kept_a;
    for (int i : res.accepted) {
      CHECK(pairs[i].a == pairs[i].b);
      kept_a.push_back(pairs[i].a);
    }
    CHECK(kept_a.size() == static_cast<size_t>(n_in));
    for (int i = 0; i < n; ++i) CHECK(res.eigenvector[i] >= 0);
    CHECK(res.eigenvector.norm() == Approx(1.0));
    // The inliers rank above every outlier.
    double min_in = 1, max_out = 0;
    for (int i = 0; i < n; ++i)
      (pairs[i].a == pairs[i].b ? min_in = std::min(min_in, res.eigenvector[i])
                                : max_out = std::max(max_out, res.eigenvector[i]));
    CHECK(min_in > max_out);
  }
}

TEST_CASE("kernel: every accepted pair respects tau with every other", "[kernel]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(1.0, 3.0);
  for (int trial = 0; trial < 40; ++trial) {
    const int na = 12, nb = 10;
    Eigen::MatrixXd ga = Eigen::MatrixXd::Zero(na, na), gb = Eigen::MatrixXd::Zero(nb, nb);
    for (int i = 0; i < na; ++i)
      for (int j = i + 1; j < na; ++j) ga(i, j) = ga(j, i) = uni(rng);
    for (int i = 0; i < nb; ++i)
      for (int j = i + 1; j < nb; ++j) gb(i, j) = gb(j, i) = uni(rng);
    std::vector<int> perm(na);
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<pfc::FeaturePair> pairs;
    for (int k = 0; k < nb; ++k) pairs.push_back({perm[k], k});
    pfc::KernelParams params;
    params.tau = 0.5 + 0.01 * trial;
    const pfc::KernelResult res = pfc::extract_kernel(pairs, ga, gb, params);
    INFO("trial " << trial);
    // Consistency and greedy maximality (an empty kernel fails the latter).
    check_invariant(pairs, ga, gb, res, params.tau);
  }
}

TEST_CASE("kernel: accepts exactly the near-isometric pairs of a constructed case", "[kernel]") {
  // Feature points on a line (geodesic distance = |x - x'|), S and S~ alike
  // for the six inliers 0..5 at x = 0..5 (pairs 0..5: (i, i)), and:
  //   pair 6: a at 6 -> b at 9, pair 7: a at 9 -> b at 6 (the two swapped):
  //     consistent with each other (3 vs 3), with no inlier (ratio <= 6/9);
  //   pair 8: a at 10 -> b at 11: ratio (10 - i)/(11 - i) in [0.83, 0.91]
  //     with inlier i, so consistent with all of them at tau = 0.75, only
  //     with i = 0, 1, 2 at tau = 0.88;
  //   pair 9: a at -3 -> b at -4.5: ratio (3 + i)/(4.5 + i) in [0.67, 0.84],
  //     below 0.75 with inliers 0 and 1.
  // The largest consistent set is {0..5, 8} at tau = 0.75 and {0..5} at 0.88.
  const std::vector<double> xa = {0, 1, 2, 3, 4, 5, 6, 9, 10, -3};
  const std::vector<double> xb = {0, 1, 2, 3, 4, 5, 6, 9, 11, -4.5};
  const int n = static_cast<int>(xa.size());
  Eigen::MatrixXd ga(n, n), gb(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      ga(i, j) = std::abs(xa[i] - xa[j]);
      gb(i, j) = std::abs(xb[i] - xb[j]);
    }
  std::vector<pfc::FeaturePair> pairs;
  for (int i = 0; i < 6; ++i) pairs.push_back({i, i});
  pairs.push_back({6, 7});
  pairs.push_back({7, 6});
  pairs.push_back({8, 8});
  pairs.push_back({9, 9});
  auto sorted = [](std::vector<int> v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  pfc::KernelParams params;
  params.tau = 0.75;
  const pfc::KernelResult loose = pfc::extract_kernel(pairs, ga, gb, params);
  CHECK(sorted(loose.accepted) == std::vector<int>{0, 1, 2, 3, 4, 5, 8});
  CHECK(loose.rejected == std::vector<int>{6, 7, 9});
  params.tau = 0.88;
  const pfc::KernelResult tight = pfc::extract_kernel(pairs, ga, gb, params);
  CHECK(sorted(tight.accepted) == std::vector<int>{0, 1, 2, 3, 4, 5});
  CHECK(tight.rejected == std::vector<int>{6, 7, 8, 9});
}

TEST_CASE("kernel: proposals are distinct consistent kernels, the winner first", "[kernel]") {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> uni(1.0, 3.0);
  int with_several = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const int na = 12, nb = 12;
    Eigen::MatrixXd ga = Eigen::MatrixXd::Zero(na, na), gb = Eigen::MatrixXd::Zero(nb, nb);
    for (int i = 0; i < na; ++i)
      for (int j = i + 1; j < na; ++j) ga(i, j) = ga(j, i) = uni(rng);
    for (int i = 0; i < nb; ++i)
      for (int j = i + 1; j < nb; ++j) gb(i, j) = gb(j, i) = uni(rng);
    std::vector<pfc::FeaturePair> pairs;
    for (int a = 0; a < na; ++a)
      for (int b = 0; b < nb; ++b)
        if ((a + b + trial) % 4 == 0) pairs.push_back({a, b});
    pfc::KernelParams params;
    params.tau = 0.7;
    params.proposals = 5;
    const pfc::KernelResult res = pfc::extract_kernel(pairs, ga, gb, params);
    INFO("trial " << trial);
    REQUIRE(!res.proposals.empty());
    CHECK(res.proposals.size() <= 5);
    CHECK(res.proposals.front() == res.accepted);
    if (res.proposals.size() > 1) ++with_several;
    std::vector<std::vector<int>> keys;
    for (size_t k = 0; k < res.proposals.size(); ++k) {
      const std::vector<int>& prop = res.proposals[k];
      if (k > 0) CHECK(prop.size() <= res.proposals[k - 1].size());
      std::vector<int> key = prop;
      std::sort(key.begin(), key.end());
      CHECK(std::find(keys.begin(), keys.end(), key) == keys.end());
      keys.push_back(key);
      for (size_t x = 0; x < prop.size(); ++x)
        for (size_t y = x + 1; y < prop.size(); ++y) {
          const pfc::FeaturePair& p = pairs[prop[x]];
          const pfc::FeaturePair& q = pairs[prop[y]];
          CHECK(p.a != q.a);
          CHECK(p.b != q.b);
          CHECK(pfc::pair_consistency(ga(p.a, q.a), gb(p.b, q.b)) >= params.tau);
        }
    }
    params.proposals = 0;
    const pfc::KernelResult none = pfc::extract_kernel(pairs, ga, gb, params);
    CHECK(none.proposals.empty());
    CHECK(none.accepted == res.accepted);
  }
  CHECK(with_several > 10);
}

TEST_CASE("kernel: degenerate inputs", "[kernel]") {
  const Eigen::MatrixXd g = Eigen::MatrixXd::Zero(1, 1);
  CHECK(pfc::extract_kernel({}, g, g).accepted.empty());
  const pfc::KernelResult one = pfc::extract_kernel({{0, 0}}, g, g);
  CHECK(one.accepted == std::vector<int>{0});
  pfc::KernelParams bad;
  bad.tau = 1.0;
  CHECK_THROWS_AS(pfc::extract_kernel({{0, 0}}, g, g, bad), pfc::Error);
}

TEST_CASE("kernel: slack adds delta to both distances", "[kernel]") {
  CHECK(pfc::pair_consistency(2.0, 4.0, 1.0) == Approx(0.6));
  CHECK(pfc::pair_consistency(0.0, 1.0, 1.0) == Approx(0.5));
  CHECK(pfc::pair_consistency(0.0, 0.0, 1.0) == 1.0);
  // Nearly coincident points: a ratio of 0.2 without slack, 0.9 with it.
  CHECK(pfc::pair_consistency(0.1, 0.5) == Approx(0.2));
  CHECK(pfc::pair_consistency(0.1, 0.5, 3.5) == Approx(0.9));
}

TEST_CASE("kernel: pairs closer than the separation are kept at most once", "[kernel]") {
  // Points on a line, S̃ = S: a cluster 0, 0.01, 0.02 and points 1, 2, 3.
  const std::vector<double> x = {0, 0.01, 0.02, 1, 2, 3};
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd g(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) g(i, j) = std::abs(x[i] - x[j]);
  std::vector<pfc::FeaturePair> pairs;
  for (int i = 0; i < n; ++i) pairs.push_back({i, i});
  pfc::KernelParams params;
  params.separation = 0;  // without sides the unit is 1 mesh unit
  CHECK(pfc::extract_kernel(pairs, g, g, params).accepted.size() == 6);
  params.separation = 0.05;
  const pfc::KernelResult res = pfc::extract_kernel(pairs, g, g, params);
  CHECK(res.accepted.size() == 4);
  int in_cluster = 0;
  for (int i : res.accepted) in_cluster += x[pairs[i].a] < 0.5;
  CHECK(in_cluster == 1);
  params.separation = -1;
  CHECK_THROWS_AS(pfc::extract_kernel(pairs, g, g, params), pfc::Error);
}
