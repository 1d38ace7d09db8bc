#include "matching/complete.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "matching/assign.h"
#include "matching/kernel.h"

namespace pfc {

namespace {

// f(x) w.r.t. the matched points `anchors` (indices into `geo`), in their order.
std::vector<double> anchor_vector(int x, const std::vector<int>& anchors,
                                  const Eigen::MatrixXd& geo, double scale) {
  std::vector<double> f(anchors.size());
  for (size_t k = 0; k < anchors.size(); ++k) f[k] = 1.0 / (1.0 + geo(x, anchors[k]) / scale);
  return f;
}

// For each row, the column of least finite cost (ties: lowest), -1 if none.
std::vector<int> nearest_in_rows(const Eigen::MatrixXd& cost) {
  std::vector<int> best(cost.rows(), -1);
  for (Eigen::Index i = 0; i < cost.rows(); ++i) {
    double lo = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < cost.cols(); ++j)
      if (cost(i, j) < lo) {
        lo = cost(i, j);
        best[i] = static_cast<int>(j);
      }
  }
  return best;
}

}  // namespace

std::vector<CompletionPair> complete_correspondences(
    const std::vector<FeaturePair>& sigma2, const Eigen::MatrixXd& geo_a,
    const Eigen::MatrixXd& geo_b, const std::vector<FeatureType>& types_a,
    const std::vector<FeatureType>& types_b, double scale_a, double scale_b,
    const CompletionParams& params) {
  OrientationParams off;
  off.enabled = false;
  return complete_correspondences(sigma2, geo_a, geo_b, Eigen::MatrixXd(), Eigen::MatrixXd(), types_a,
                                  types_b, scale_a, scale_b, params, off);
}

namespace {

std::vector<CompletionPair> complete_impl(
    const std::vector<FeaturePair>& sigma2, const Eigen::MatrixXd& geo_a,
    const Eigen::MatrixXd& geo_b, const Eigen::MatrixXd& bear_a, const Eigen::MatrixXd& bear_b,
    const std::vector<FeatureType>& types_a, const std::vector<FeatureType>& types_b,
    double scale_a, double scale_b, const CompletionParams& params,
    const OrientationParams& orientation, ObserverCheck& check);

}  // namespace

std::vector<CompletionPair> complete_correspondences(
    const std::vector<FeaturePair>& sigma2, const Eigen::MatrixXd& geo_a,
    const Eigen::MatrixXd& geo_b, const Eigen::MatrixXd& bear_a, const Eigen::MatrixXd& bear_b,
    const std::vector<FeatureType>& types_a, const std::vector<FeatureType>& types_b,
    double scale_a, double scale_b, const CompletionParams& params,
    const OrientationParams& orientation) {
  const FeatureSide none;
  ObserverParams off;
  off.enabled = false;
  ObserverCheck check(none, none, off);
  return complete_impl(sigma2, geo_a, geo_b, bear_a, bear_b, types_a, types_b, scale_a, scale_b,
                       params, orientation, check);
}

std::vector<CompletionPair> complete_correspondences(
    const std::vector<FeaturePair>& sigma2, const FeatureSide& a, const FeatureSide& b,
    const CompletionParams& params, const OrientationParams& orientation,
    const ObserverParams& observers) {
  std::vector<FeatureType> types_a, types_b;
  for (const Feature& x : a.features) types_a.push_back(x.type);
  for (const Feature& x : b.features) types_b.push_back(x.type);
  ObserverParams obs = observers;
  obs.enabled = observers.enabled && orientation.enabled;
  ObserverCheck check(a, b, obs);
  return complete_impl(sigma2, a.geodesics, b.geodesics, a.bearings, b.bearings, types_a, types_b,
                       a.scale, b.scale, params, orientation, check);
}

namespace {

std::vector<CompletionPair> complete_impl(
    const std::vector<FeaturePair>& sigma2, const Eigen::MatrixXd& geo_a,
    const Eigen::MatrixXd& geo_b, const Eigen::MatrixXd& bear_a, const Eigen::MatrixXd& bear_b,
    const std::vector<FeatureType>& types_a, const std::vector<FeatureType>& types_b,
    double scale_a, double scale_b, const CompletionParams& params,
    const OrientationParams& orientation, ObserverCheck& check) {
  if (!(params.tau > 0 && params.tau < 1))
    throw Error("complete: tau must lie in (0, 1), got " + std::to_string(params.tau));
  if (!(scale_a > 0) || !(scale_b > 0)) throw Error("complete: scales must be > 0");
  if (!(params.slack >= 0)) throw Error("complete: slack must be >= 0");
  const int n_a = static_cast<int>(geo_a.rows());
  const int n_b = static_cast<int>(geo_b.rows());
  if (static_cast<int>(types_a.size()) != n_a || static_cast<int>(types_b.size()) != n_b)
    throw Error("complete: feature types and geodesic matrices differ in size");
  std::vector<CompletionPair> added;
  if (sigma2.empty()) return added;

  std::vector<char> matched_a(n_a, 0), matched_b(n_b, 0);
  std::vector<int> anchors_a, anchors_b;
  for (const FeaturePair& p : sigma2) {
    if (p.a < 0 || p.a >= n_a || p.b < 0 || p.b >= n_b)
      throw Error("complete: pair index out of range");
    matched_a[p.a] = matched_b[p.b] = 1;
    check.add(p);
    anchors_a.push_back(p.a);
    anchors_b.push_back(p.b);
  }
  std::vector<int> rest_a, rest_b;  // X_R and X̃_R, increasing indices
  for (int i = 0; i < n_a; ++i)
    if (!matched_a[i]) rest_a.push_back(i);
  for (int j = 0; j < n_b; ++j)
    if (!matched_b[j]) rest_b.push_back(j);
  if (rest_a.empty() || rest_b.empty()) return added;

  std::vector<std::vector<double>> vec_a, vec_b;
  for (int x : rest_a) vec_a.push_back(anchor_vector(x, anchors_a, geo_a, scale_a));
  for (int x : rest_b) vec_b.push_back(anchor_vector(x, anchors_b, geo_b, scale_b));
  const Eigen::MatrixXd psi = dissimilarity_matrix(vec_a, vec_b);
  Eigen::MatrixXd cost = psi;
  if (!params.allow_mixed_types)
    for (size_t r = 0; r < rest_a.size(); ++r)
      for (size_t q = 0; q < rest_b.size(); ++q)
        if (types_a[rest_a[r]] != types_b[rest_b[q]]) cost(r, q) = kForbidden;

  const std::vector<int> nn_a = nearest_in_rows(cost);
  const std::vector<int> nn_b = nearest_in_rows(cost.transpose());
  std::vector<CompletionPair> candidates;
  for (size_t r = 0; r < rest_a.size(); ++r) {
    const int q = nn_a[r];
    if (q < 0 || nn_b[q] != static_cast<int>(r)) continue;
    candidates.push_back({{rest_a[r], rest_b[q]}, psi(r, q)});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const CompletionPair& l, const CompletionPair& r) { return l.cost < r.cost; });

  std::vector<FeaturePair> kept = sigma2;
  const double slack = params.slack * 0.5 * (scale_a + scale_b);
  auto accept = [&](const CompletionPair& cand) {
    if (matched_a[cand.pair.a] || matched_b[cand.pair.b]) return;
    for (const FeaturePair& p : kept)
      if (pair_consistency(geo_a(cand.pair.a, p.a), geo_b(cand.pair.b, p.b), slack) < params.tau) return;
    if (orientation_rejects(orientation_votes(cand.pair, kept, bear_a, bear_b, orientation), orientation))
      return;
    if (check.available() && check.rejects(cand.pair)) return;
    kept.push_back(cand.pair);
    check.add(cand.pair);
    added.push_back(cand);
    matched_a[cand.pair.a] = matched_b[cand.pair.b] = 1;
  };
  for (const CompletionPair& cand : candidates) accept(cand);

  // Further rounds: every pair kept so far is an anchor, and the points still
  // unmatched are assigned by the Hungarian method on their anchor vectors.
  for (int round = 0; round < params.rounds; ++round) {
    std::vector<int> ra, rb, anc_a, anc_b;
    for (int i = 0; i < n_a; ++i)
      if (!matched_a[i]) ra.push_back(i);
    for (int j = 0; j < n_b; ++j)
      if (!matched_b[j]) rb.push_back(j);
    if (ra.empty() || rb.empty()) break;
    for (const FeaturePair& p : kept) {
      anc_a.push_back(p.a);
      anc_b.push_back(p.b);
    }
    std::vector<std::vector<double>> va, vb;
    for (int x : ra) va.push_back(anchor_vector(x, anc_a, geo_a, scale_a));
    for (int x : rb) vb.push_back(anchor_vector(x, anc_b, geo_b, scale_b));
    const Eigen::MatrixXd psi_r = dissimilarity_matrix(va, vb);
    Eigen::MatrixXd cost_r = psi_r;
    if (!params.allow_mixed_types)
      for (size_t r = 0; r < ra.size(); ++r)
        for (size_t q = 0; q < rb.size(); ++q)
          if (types_a[ra[r]] != types_b[rb[q]]) cost_r(r, q) = kForbidden;
    std::vector<CompletionPair> round_candidates;
    if (params.candidates > 0) {
      // Each point's k least-Ψ partners, both ways (the tests then choose).
      std::vector<std::pair<int, int>> seen;
      auto add_best = [&](int r, int q) {
        if (!std::isfinite(cost_r(r, q))) return;
        seen.push_back({r, q});
      };
      std::vector<std::pair<double, int>> row;
      for (int r = 0; r < static_cast<int>(ra.size()); ++r) {
        row.clear();
        for (int q = 0; q < static_cast<int>(rb.size()); ++q) row.push_back({cost_r(r, q), q});
        const int k = std::min<int>(params.candidates, static_cast<int>(row.size()));
        std::partial_sort(row.begin(), row.begin() + k, row.end());
        for (int e = 0; e < k; ++e) add_best(r, row[e].second);
      }
      for (int q = 0; q < static_cast<int>(rb.size()); ++q) {
        row.clear();
        for (int r = 0; r < static_cast<int>(ra.size()); ++r) row.push_back({cost_r(r, q), r});
        const int k = std::min<int>(params.candidates, static_cast<int>(row.size()));
        std::partial_sort(row.begin(), row.begin() + k, row.end());
        for (int e = 0; e < k; ++e) add_best(row[e].second, q);
      }
      std::sort(seen.begin(), seen.end());
      seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
      for (const auto& rq : seen)
        round_candidates.push_back({{ra[rq.first], rb[rq.second]}, psi_r(rq.first, rq.second)});
    } else {
      const Assignment asg = solve_assignment(cost_r);
      for (size_t r = 0; r < ra.size(); ++r) {
        const int q = asg.row_to_col[r];
        if (q < 0 || !std::isfinite(cost_r(r, q))) continue;
        round_candidates.push_back({{ra[r], rb[q]}, psi_r(r, q)});
      }
    }
    std::stable_sort(round_candidates.begin(), round_candidates.end(),
                     [](const CompletionPair& l, const CompletionPair& r) { return l.cost < r.cost; });
    const size_t before = added.size();
    for (const CompletionPair& cand : round_candidates) accept(cand);
    if (added.size() == before) break;
  }
  return added;
}

}  // namespace

}  // namespace pfc
