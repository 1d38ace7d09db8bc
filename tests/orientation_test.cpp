// Tests of common/orientation.h: the cyclic order of bearings votes for an
// orientation-preserving map and against a mirror, and the precomputed
// BearingTable votes exactly as the bearing matrix does.
#include <cmath>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "orientation.h"

namespace {

// Bearings of points of the plane: b(i, j) = direction from point i to point j,
// in a frame at i turned by turn[i]; inf on the diagonal.
Eigen::MatrixXd planar_bearings(const std::vector<Eigen::Vector2d>& p, const std::vector<double>& turn) {
  const int n = static_cast<int>(p.size());
  Eigen::MatrixXd b(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector2d d = p[j] - p[i];
      b(i, j) = i == j ? std::numeric_limits<double>::infinity() : std::atan2(d.y(), d.x()) - turn[i];
      if (i != j) b(i, j) = std::remainder(b(i, j), 2 * M_PI);
    }
  return b;
}

}  // namespace

TEST_CASE("orientation: a rotated copy agrees, a mirrored copy disagrees", "[orientation]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-10.0, 10.0), angle(-M_PI, M_PI);
  const int n = 8;
  std::vector<Eigen::Vector2d> p, mirror;
  std::vector<double> turn_a(n), turn_b(n);
  for (int i = 0; i < n; ++i) {
    p.emplace_back(uni(rng), uni(rng));
    mirror.emplace_back(-p.back().x(), p.back().y());
    turn_a[i] = angle(rng);
    turn_b[i] = angle(rng);
  }
  const Eigen::MatrixXd a = planar_bearings(p, turn_a), b = planar_bearings(p, turn_b),
                        m = planar_bearings(mirror, turn_b);
  std::vector<pfc::FeaturePair> kept;
  for (int i = 1; i < n; ++i) kept.push_back({i, i});
  pfc::OrientationParams params;
  const pfc::OrientationVotes same = pfc::orientation_votes({0, 0}, kept, a, b, params);
  CHECK(same.agree > 0);
  CHECK(same.disagree == 0);
  CHECK_FALSE(pfc::orientation_rejects(same, params));
  const pfc::OrientationVotes mirrored = pfc::orientation_votes({0, 0}, kept, a, m, params);
  CHECK(mirrored.disagree > 0);
  CHECK(mirrored.agree == 0);
  CHECK(pfc::orientation_rejects(mirrored, params));
}

TEST_CASE("orientation: a BearingTable votes as its matrix, also at |sin| = min_sin and undefined bearings",
          "[orientation]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::uniform_int_distribution<int> pick(0, 9);
  const int n = 14;
  const double inf = std::numeric_limits<double>::infinity();
  for (double min_sin : {0.1, 0.0, 0.5}) {
    const double edge = std::asin(min_sin);  // u - w here gives |sin| = min_sin (to rounding)
    Eigen::MatrixXd a(n, n), b(n, n);
    for (Eigen::MatrixXd* mat : {&a, &b})
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          double u = angle(rng);
          const int kind = pick(rng);
          // Bearings that sit on the decision edges against the row's first
          // entry: sin(u - w) within a few ulps of +-min_sin, 0, +-1.
          const double w = j > 0 ? (*mat)(i, 0) : 0.0;
          if (j > 0 && kind == 0) u = w + edge;
          if (j > 0 && kind == 1) u = w - edge;
          if (j > 0 && kind == 2) u = w + M_PI - edge;
          if (j > 0 && kind == 3) u = std::nextafter(w + edge, inf);
          if (j > 0 && kind == 4) u = w;
          if (kind == 5) u = inf;
          if (kind == 6 && j > 0) u = w + M_PI;
          (*mat)(i, j) = u;
        }
    const pfc::BearingTable ta(a), tb(b);
    pfc::OrientationParams params;
    params.min_sin = min_sin;
    std::vector<pfc::FeaturePair> kept;
    for (int i = 1; i < n; ++i) kept.push_back({i, (i * 5) % n});
    for (int c = 0; c < n; ++c) {
      const pfc::FeaturePair cand{c, (c * 3 + 1) % n};
      const pfc::OrientationVotes from_matrix = pfc::orientation_votes(cand, kept, a, b, params);
      const pfc::OrientationVotes from_table = pfc::orientation_votes(cand, kept, ta, tb, params);
      CHECK(from_table.agree == from_matrix.agree);
      CHECK(from_table.disagree == from_matrix.disagree);
    }
  }
}
