#include "matching/orientation.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pfc {
namespace {

// The vote of one anchor: +1 / -1 the sign of s = std::sin(x), 0 when
// |s| < min_sin (not decisive).
int sine_vote(double x, double min_sin) {
  const double s = std::sin(x);
  if (std::abs(s) < min_sin) return 0;
  return s > 0 ? 1 : -1;
}

// The same vote without the sine where x lies clearly inside one of the
// arcs sin(x) decides on: with a = asin(min_sin), |sin x| >= min_sin on
// [a, pi - a] and [pi + a, 2 pi - a] (in |x|, x in (-2 pi, 2 pi)). Within
// kArcMargin of an arc's end (far more than the rounding of std::sin, of a
// and of pi: the sine moves by >= 1e-10 there for min_sin <= 0.99) it asks
// std::sin, so the vote is sine_vote's bit for bit.
constexpr double kArcMargin = 1e-9;
struct Arcs {
  explicit Arcs(double s)
      : min_sin(s), a(s >= 0 && s <= 0.99 ? std::asin(s) : std::numeric_limits<double>::quiet_NaN()) {}
  double min_sin;
  double a;  // NaN: always ask std::sin
  int vote(double x) const {
    const double y = std::abs(x), d = kArcMargin;
    if (y < 2 * M_PI - 1e-6) {  // (a, NaN: every test below is false)
      if (y > a + d && y < M_PI - a - d) return x > 0 ? 1 : -1;
      if (y > M_PI + a + d && y < 2 * M_PI - a - d) return x > 0 ? -1 : 1;
      if (y < a - d || (y > M_PI - a + d && y < M_PI + a - d) || y > 2 * M_PI - a + d) return 0;
    }
    return sine_vote(x, min_sin);
  }
};

// +1 / -1: the sign of sin(b(i, j) - b(i, k)); 0: not decisive or undefined.
int turn(const Eigen::MatrixXd& b, int i, int j, int k, const Arcs& arcs) {
  const double u = b(i, j), w = b(i, k);
  if (!std::isfinite(u) || !std::isfinite(w)) return 0;
  return arcs.vote(u - w);
}

void vote(const Eigen::MatrixXd& ba, const Eigen::MatrixXd& bb, const FeaturePair& p,
          const FeaturePair& q, const FeaturePair& r, const Arcs& arcs, OrientationVotes& v) {
  const int sa = turn(ba, p.a, q.a, r.a, arcs);
  const int sb = turn(bb, p.b, q.b, r.b, arcs);
  if (sa == 0 || sb == 0) return;
  if (sa == sb) ++v.agree;
  else ++v.disagree;
}

}  // namespace

OrientationVotes orientation_votes(const FeaturePair& cand, const std::vector<FeaturePair>& kept,
                                   const Eigen::MatrixXd& bear_a, const Eigen::MatrixXd& bear_b,
                                   const OrientationParams& params) {
  OrientationVotes v;
  if (!params.enabled || bear_a.size() == 0 || bear_b.size() == 0) return v;
  const Arcs arcs(params.min_sin);
  for (size_t i = 0; i < kept.size(); ++i)
    for (size_t j = i + 1; j < kept.size(); ++j) {
      vote(bear_a, bear_b, cand, kept[i], kept[j], arcs, v);
      vote(bear_a, bear_b, kept[i], kept[j], cand, arcs, v);
      vote(bear_a, bear_b, kept[j], cand, kept[i], arcs, v);
    }
  return v;
}

OrientationVotes orientation_votes_from(const FeaturePair& cand, const std::vector<FeaturePair>& kept,
                                        size_t first, const Eigen::MatrixXd& bear_a,
                                        const Eigen::MatrixXd& bear_b, const OrientationParams& params) {
  OrientationVotes v;
  if (!params.enabled || bear_a.size() == 0 || bear_b.size() == 0) return v;
  const Arcs arcs(params.min_sin);
  for (size_t j = std::max<size_t>(first, 1); j < kept.size(); ++j)
    for (size_t i = 0; i < j; ++i) {
      vote(bear_a, bear_b, cand, kept[i], kept[j], arcs, v);
      vote(bear_a, bear_b, kept[i], kept[j], cand, arcs, v);
      vote(bear_a, bear_b, kept[j], cand, kept[i], arcs, v);
    }
  return v;
}

bool orientation_rejects(const OrientationVotes& votes, const OrientationParams& params) {
  if (!params.enabled) return false;
  const int n = votes.agree + votes.disagree;
  if (n < params.min_votes) return false;
  return votes.disagree > params.max_disagree * n;
}

}  // namespace pfc
