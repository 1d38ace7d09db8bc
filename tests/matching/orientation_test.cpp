// Tests of common/matching/orientation.h: the cyclic order of bearings votes for an
// orientation-preserving map and against a mirror, and the votes are those
// of the sine itself, also where its value sits on the decision's edges.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "matching/orientation.h"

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

namespace {

// The votes by the definition: the sign of std::sin(u - w), 0 below min_sin.
int reference_turn(const Eigen::MatrixXd& b, int i, int j, int k, double min_sin) {
  const double u = b(i, j), w = b(i, k);
  if (!std::isfinite(u) || !std::isfinite(w)) return 0;
  const double s = std::sin(u - w);
  if (std::abs(s) < min_sin) return 0;
  return s > 0 ? 1 : -1;
}

pfc::OrientationVotes reference_votes(const pfc::FeaturePair& cand, const std::vector<pfc::FeaturePair>& kept,
                                      const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double min_sin) {
  pfc::OrientationVotes v;
  auto vote = [&](const pfc::FeaturePair& p, const pfc::FeaturePair& q, const pfc::FeaturePair& r) {
    const int sa = reference_turn(a, p.a, q.a, r.a, min_sin), sb = reference_turn(b, p.b, q.b, r.b, min_sin);
    if (sa == 0 || sb == 0) return;
    if (sa == sb) ++v.agree;
    else ++v.disagree;
  };
  for (size_t i = 0; i < kept.size(); ++i)
    for (size_t j = i + 1; j < kept.size(); ++j) {
      vote(cand, kept[i], kept[j]);
      vote(kept[i], kept[j], cand);
      vote(kept[j], cand, kept[i]);
    }
  return v;
}

}  // namespace

TEST_CASE("orientation: the votes are the sine's, also at |sin| = min_sin, sin = 0 and undefined bearings",
          "[orientation]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::uniform_int_distribution<int> pick(0, 11);
  const int n = 14;
  const double inf = std::numeric_limits<double>::infinity();
  for (double min_sin : {0.1, 0.0, 0.5, 0.995, 1.0}) {
    const double edge = std::asin(min_sin);  // u - w here gives |sin| = min_sin (to rounding)
    Eigen::MatrixXd a(n, n), b(n, n);
    for (Eigen::MatrixXd* mat : {&a, &b})
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          double u = angle(rng);
          const int kind = pick(rng);
          // Bearings on the decision edges against the row's first entry:
          // sin(u - w) within a few ulps of +-min_sin, 0, +-1.
          const double w = j > 0 ? (*mat)(i, 0) : 0.0;
          if (j > 0 && kind == 0) u = w + edge;
          if (j > 0 && kind == 1) u = w - edge;
          if (j > 0 && kind == 2) u = w + M_PI - edge;
          if (j > 0 && kind == 3) u = std::nextafter(w + edge, inf);
          if (j > 0 && kind == 4) u = w;
          if (kind == 5) u = inf;
          if (j > 0 && kind == 6) u = w + M_PI;
          if (j > 0 && kind == 7) u = w - M_PI - edge;
          if (j > 0 && kind == 8) u = std::nextafter(w - 2 * M_PI + edge, -inf);
          (*mat)(i, j) = u;
        }
    pfc::OrientationParams params;
    params.min_sin = min_sin;
    std::vector<pfc::FeaturePair> kept;
    for (int i = 1; i < n; ++i) kept.push_back({i, (i * 5) % n});
    for (int c = 0; c < n; ++c) {
      const pfc::FeaturePair cand{c, (c * 3 + 1) % n};
      const pfc::OrientationVotes got = pfc::orientation_votes(cand, kept, a, b, params);
      const pfc::OrientationVotes want = reference_votes(cand, kept, a, b, min_sin);
      CHECK(got.agree == want.agree);
      CHECK(got.disagree == want.disagree);
    }
  }
}

TEST_CASE("orientation: one anchor's vote is the sine's for angles a few ulps around every edge", "[orientation]") {
  const double inf = std::numeric_limits<double>::infinity();
  // A: only anchor 0 is defined, its turn is the sign of sin(x - 0);
  // B: a clear +1 there. The votes then show A's turn alone.
  Eigen::MatrixXd a = Eigen::MatrixXd::Constant(3, 3, inf), b = a;
  b(0, 1) = 1.0;
  b(0, 2) = 0.0;
  a(0, 2) = 0.0;
  const std::vector<pfc::FeaturePair> kept{{1, 1}, {2, 2}};
  long checked = 0;
  for (double min_sin : {0.1, 0.0, 0.3, 0.9, 0.99, 0.995}) {
    pfc::OrientationParams params;
    params.min_sin = min_sin;
    const double e = std::asin(min_sin);
    for (double centre : {e, M_PI - e, M_PI + e, 2 * M_PI - e, 0.0, M_PI, 2 * M_PI, 1e-6, 2 * M_PI - 1e-6})
      for (double sign : {1.0, -1.0}) {
        double x = sign * centre;
        for (int k = 0; k < 60; ++k) x = std::nextafter(x, -inf);
        for (int k = 0; k < 120; ++k, x = std::nextafter(x, inf)) {
          a(0, 1) = x;
          const pfc::OrientationVotes got = pfc::orientation_votes({0, 0}, kept, a, b, params);
          const pfc::OrientationVotes want = reference_votes({0, 0}, kept, a, b, min_sin);
          REQUIRE(got.agree == want.agree);
          REQUIRE(got.disagree == want.disagree);
          ++checked;
        }
      }
  }
  CHECK(checked == 6 * 9 * 2 * 120);
}

TEST_CASE("orientation: votes from the later pairs add up to the votes against the whole kept set",
          "[orientation]") {
  // A noisy partly mirrored world (both agreeing and disagreeing votes), some
  // bearings undefined: for every split point, votes(kept[0, first)) +
  // votes_from(kept, first) = votes(kept), and votes_from(kept, 0) = votes(kept).
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uni(-10.0, 10.0), angle(-M_PI, M_PI), noise(-1.0, 1.0);
  const int n = 14;
  std::vector<Eigen::Vector2d> p, q;
  std::vector<double> turn_a(n), turn_b(n);
  for (int i = 0; i < n; ++i) {
    p.emplace_back(uni(rng), uni(rng));
    q.emplace_back(i % 3 ? p.back().x() : -p.back().x(), p.back().y());
    turn_a[i] = angle(rng);
    turn_b[i] = angle(rng);
  }
  const Eigen::MatrixXd ba = planar_bearings(p, turn_a);
  Eigen::MatrixXd bb = planar_bearings(q, turn_b);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j) bb(i, j) += 0.3 * noise(rng);
  bb(2, 5) = std::numeric_limits<double>::quiet_NaN();
  pfc::OrientationParams params;
  std::vector<pfc::FeaturePair> kept;
  for (int i = 1; i < n; ++i) kept.push_back({i, i});
  const pfc::FeaturePair cand{0, 0};
  const pfc::OrientationVotes all = pfc::orientation_votes(cand, kept, ba, bb, params);
  CHECK(all.agree > 0);
  CHECK(all.disagree > 0);
  for (size_t first = 0; first <= kept.size() + 1; ++first) {
    const std::vector<pfc::FeaturePair> head(kept.begin(), kept.begin() + std::min(first, kept.size()));
    const pfc::OrientationVotes a = pfc::orientation_votes(cand, head, ba, bb, params);
    const pfc::OrientationVotes b = pfc::orientation_votes_from(cand, kept, first, ba, bb, params);
    CHECK(a.agree + b.agree == all.agree);
    CHECK(a.disagree + b.disagree == all.disagree);
  }
  params.enabled = false;
  CHECK(pfc::orientation_votes_from(cand, kept, 0, ba, bb, params).agree == 0);
}
