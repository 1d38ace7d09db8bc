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

void vote(const Eigen::MatrixXd& ba, const Eigen::MatrixXd& bb, const FeaturePair& p,
          const FeaturePair& q, const FeaturePair& r, double min_sin, OrientationVotes& v) {
  const int sa = turn(ba, p.a, q.a, r.a, min_sin);
  const int sb = turn(bb, p.b, q.b, r.b, min_sin);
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
  for (size_t i = 0; i < kept.size(); ++i)
    for (size_t j = i + 1; j < kept.size(); ++j) {
      vote(bear_a, bear_b, cand, kept[i], kept[j], params.min_sin, v);
      vote(bear_a, bear_b, kept[i], kept[j], cand, params.min_sin, v);
      vote(bear_a, bear_b, kept[j], cand, kept[i], params.min_sin, v);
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
