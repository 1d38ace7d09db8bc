#include "matching/verification.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace pfc {

VerificationResult verify_correspondences(const std::vector<FeaturePair>& pairs,
                                          const Eigen::MatrixXd& geo_a, const Eigen::MatrixXd& geo_b,
                                          const std::vector<FeatureType>& types_a,
                                          const std::vector<FeatureType>& types_b, double scale_a,
                                          double scale_b, const VerificationParams& params) {
  if (!(scale_a > 0) || !(scale_b > 0)) throw Error("verify: scales must be > 0");
  if (!(params.ratio > 0)) throw Error("verify: ratio must be > 0");
  const int n_a = static_cast<int>(geo_a.rows());
  const int n_b = static_cast<int>(geo_b.rows());
  if (static_cast<int>(types_a.size()) != n_a || static_cast<int>(types_b.size()) != n_b)
    throw Error("verify: feature types and geodesic matrices differ in size");
  for (const FeaturePair& p : pairs)
    if (p.a < 0 || p.a >= n_a || p.b < 0 || p.b >= n_b) throw Error("verify: pair index out of range");

  VerificationResult result;
  std::vector<int> live(pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) live[i] = static_cast<int>(i);
  if (!params.enabled) {
    result.kept = live;
    return result;
  }
  // f values of every feature point w.r.t. every input pair's point (columns
  // of the pairs), computed once: fa(x, k) = 1/(1 + g_a(x, a_k)/s_a).
  const int n = static_cast<int>(pairs.size());
  Eigen::MatrixXd fa(n_a, n), fb(n_b, n);
  for (int k = 0; k < n; ++k) {
    for (int x = 0; x < n_a; ++x) fa(x, k) = 1.0 / (1.0 + geo_a(x, pairs[k].a) / scale_a);
    for (int y = 0; y < n_b; ++y) fb(y, k) = 1.0 / (1.0 + geo_b(y, pairs[k].b) / scale_b);
  }
  const double ex_a = params.exclusion * scale_a, ex_b = params.exclusion * scale_b;
  // Sum over the live pairs k != i of |fa(x, k) - fb(y, k)|.
  auto psi_sum = [&](int x, int y, int skip) {
    double s = 0;
    for (int k : live)
      if (k != skip) s += std::abs(fa(x, k) - fb(y, k));
    return s;
  };
  const double inf = std::numeric_limits<double>::infinity();
  // The live position of the most contradicted pair, -1 if none is.
  auto most_contradicted = [&](double& worst) {
    worst = -1;
    int worst_pos = -1;
    for (size_t pos = 0; pos < live.size(); ++pos) {
      const int i = live[pos];
      const int x = pairs[i].a, y = pairs[i].b;
      const double own = psi_sum(x, y, i);
      double alt = inf;
      for (int y2 = 0; y2 < n_b; ++y2) {
        if (y2 == y || !(geo_b(y, y2) > ex_b)) continue;
        if (!params.allow_mixed_types && types_b[y2] != types_a[x]) continue;
        alt = std::min(alt, psi_sum(x, y2, i));
      }
      for (int x2 = 0; x2 < n_a; ++x2) {
        if (x2 == x || !(geo_a(x, x2) > ex_a)) continue;
        if (!params.allow_mixed_types && types_a[x2] != types_b[y]) continue;
        alt = std::min(alt, psi_sum(x2, y, i));
      }
      if (!std::isfinite(alt)) continue;  // nothing to compare with
      const double r = own / std::max(alt, 1e-300);
      if (own > params.ratio * alt && r > worst) {
        worst = r;
        worst_pos = static_cast<int>(pos);
      }
    }
    return worst_pos;
  };
  const int floor = verification_floor(params);
  while (static_cast<int>(live.size()) > floor) {
    double worst = -1;
    const int worst_pos = most_contradicted(worst);
    if (worst_pos < 0) break;
    result.removed.push_back(live[worst_pos]);
    result.removed_ratio.push_back(worst);
    live.erase(live.begin() + worst_pos);
  }
  if (!result.removed.empty() && static_cast<int>(live.size()) <= floor) {
    double worst = -1;
    result.floor_reached = most_contradicted(worst) >= 0;
  }
  result.kept = live;
  return result;
}

}  // namespace pfc
