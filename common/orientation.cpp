#include "orientation.h"

#include <cmath>

namespace pfc {
namespace {

// +1 / -1: the sign of sin(b(i, j) - b(i, k)); 0: not decisive or undefined.
int turn(const Eigen::MatrixXd& b, int i, int j, int k, double min_sin) {
  const double u = b(i, j), w = b(i, k);
  if (!std::isfinite(u) || !std::isfinite(w)) return 0;
  const double s = std::sin(u - w);
  if (std::abs(s) < min_sin) return 0;
  return s > 0 ? 1 : -1;
}

// turn(t.bearings, ...) from the table: the product formula is within ~1e-15
// of std::sin(u - w), so a value farther than kMargin from min_sin decides
// as std::sin would; closer ones ask std::sin.
constexpr double kMargin = 1e-9;
int turn(const BearingTable& t, int i, int j, int k, double min_sin) {
  const BearingTable::Item& x = t.at(i, j);
  const BearingTable::Item& y = t.at(i, k);
  if (!std::isfinite(x.bearing) || !std::isfinite(y.bearing)) return 0;
  const double s = x.sin * y.cos - x.cos * y.sin;
  const double m = std::abs(s);
  if (!(std::abs(m - min_sin) > kMargin)) return turn(t.bearings, i, j, k, min_sin);
  if (m < min_sin) return 0;
  return s > 0 ? 1 : -1;
}

template <class Bearings>
void vote(const Bearings& ba, const Bearings& bb, const FeaturePair& p,
          const FeaturePair& q, const FeaturePair& r, double min_sin, OrientationVotes& v) {
  // (ba, bb: Eigen::MatrixXd or BearingTable, the same votes.)
  const int sa = turn(ba, p.a, q.a, r.a, min_sin);
  const int sb = turn(bb, p.b, q.b, r.b, min_sin);
  if (sa == 0 || sb == 0) return;
  if (sa == sb) ++v.agree;
  else ++v.disagree;
}

template <class Bearings>
OrientationVotes votes_over(const FeaturePair& cand, const std::vector<FeaturePair>& kept,
                            const Bearings& bear_a, const Bearings& bear_b, const OrientationParams& params) {
  OrientationVotes v;
  for (size_t i = 0; i < kept.size(); ++i)
    for (size_t j = i + 1; j < kept.size(); ++j) {
      vote(bear_a, bear_b, cand, kept[i], kept[j], params.min_sin, v);
      vote(bear_a, bear_b, kept[i], kept[j], cand, params.min_sin, v);
      vote(bear_a, bear_b, kept[j], cand, kept[i], params.min_sin, v);
    }
  return v;
}

}  // namespace

BearingTable::BearingTable(const Eigen::MatrixXd& b)
    : bearings(b), n(static_cast<int>(b.cols())) {
  items.resize(static_cast<size_t>(b.rows()) * static_cast<size_t>(b.cols()));
  for (Eigen::Index i = 0; i < b.rows(); ++i)
    for (Eigen::Index j = 0; j < b.cols(); ++j) {
      const double u = b(i, j);
      items[static_cast<size_t>(i * b.cols() + j)] = {u, std::sin(u), std::cos(u)};
    }
}

OrientationVotes orientation_votes(const FeaturePair& cand, const std::vector<FeaturePair>& kept,
                                   const Eigen::MatrixXd& bear_a, const Eigen::MatrixXd& bear_b,
                                   const OrientationParams& params) {
  if (!params.enabled || bear_a.size() == 0 || bear_b.size() == 0) return {};
  return votes_over(cand, kept, bear_a, bear_b, params);
}

OrientationVotes orientation_votes(const FeaturePair& cand, const std::vector<FeaturePair>& kept,
                                   const BearingTable& bear_a, const BearingTable& bear_b,
                                   const OrientationParams& params) {
  if (!params.enabled || bear_a.bearings.size() == 0 || bear_b.bearings.size() == 0) return {};
  return votes_over(cand, kept, bear_a, bear_b, params);
}

bool orientation_rejects(const OrientationVotes& votes, const OrientationParams& params) {
  if (!params.enabled) return false;
  const int n = votes.agree + votes.disagree;
  if (n < params.min_votes) return false;
  return votes.disagree > params.max_disagree * n;
}

}  // namespace pfc
