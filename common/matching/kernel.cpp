#include "matching/kernel.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "core/error.h"

namespace pfc {

double pair_consistency(double d_a, double d_b, double slack) {
  const bool inf_a = std::isinf(d_a), inf_b = std::isinf(d_b);
  if (inf_a || inf_b) return (inf_a && inf_b) ? 1.0 : 0.0;
  d_a = std::max(d_a, 0.0) + slack;
  d_b = std::max(d_b, 0.0) + slack;
  if (d_a <= 0 || d_b <= 0) return (d_a <= 0 && d_b <= 0) ? 1.0 : 0.0;
  return std::min(d_a / d_b, d_b / d_a);
}

KernelWeight parse_kernel_weight(const std::string& name) {
  if (name == "ratio") return KernelWeight::Ratio;
  if (name == "linear") return KernelWeight::Linear;
  throw Error("unknown kernel weight '" + name + "' (expected ratio or linear)");
}

std::string to_string(KernelWeight weight) {
  return weight == KernelWeight::Ratio ? "ratio" : "linear";
}

Eigen::MatrixXd consistency_matrix(const std::vector<FeaturePair>& pairs,
                                   const Eigen::MatrixXd& geo_a, const Eigen::MatrixXd& geo_b,
                                   double slack) {
  const int n = static_cast<int>(pairs.size());
  for (const FeaturePair& p : pairs)
    if (p.a < 0 || p.a >= geo_a.rows() || p.b < 0 || p.b >= geo_b.rows())
      throw Error("kernel: pair index out of range of the geodesic matrices");
  Eigen::MatrixXd c = Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double d_a = geo_a(pairs[i].a, pairs[j].a);
      const double d_b = geo_b(pairs[i].b, pairs[j].b);
      c(i, j) = c(j, i) = pair_consistency(d_a, d_b, slack);
    }
  return c;
}

KernelResult extract_kernel(const std::vector<FeaturePair>& pairs, const Eigen::MatrixXd& geo_a,
                            const Eigen::MatrixXd& geo_b, const KernelParams& params) {
  OrientationParams off;
  off.enabled = false;
  return extract_kernel(pairs, geo_a, geo_b, Eigen::MatrixXd(), Eigen::MatrixXd(), params, off);
}

KernelResult extract_kernel(const std::vector<FeaturePair>& pairs, const Eigen::MatrixXd& geo_a,
                            const Eigen::MatrixXd& geo_b, const Eigen::MatrixXd& bear_a,
                            const Eigen::MatrixXd& bear_b, const KernelParams& params,
                            const OrientationParams& orientation) {
  FeatureSide a, b;  // no observers: the check is unavailable
  ObserverParams off;
  off.enabled = false;
  return extract_kernel(pairs, geo_a, geo_b, bear_a, bear_b, a, b, params, orientation, off);
}

KernelResult extract_kernel(const std::vector<FeaturePair>& pairs, const FeatureSide& a,
                            const FeatureSide& b, const KernelParams& params,
                            const OrientationParams& orientation, const ObserverParams& observers) {
  return extract_kernel(pairs, a.geodesics, b.geodesics, a.bearings, b.bearings, a, b, params,
                        orientation, observers);
}

KernelResult extract_kernel(const std::vector<FeaturePair>& pairs, const Eigen::MatrixXd& geo_a,
                            const Eigen::MatrixXd& geo_b, const Eigen::MatrixXd& bear_a,
                            const Eigen::MatrixXd& bear_b, const FeatureSide& side_a,
                            const FeatureSide& side_b, const KernelParams& params,
                            const OrientationParams& orientation, const ObserverParams& observers) {
  if (!(params.tau > 0 && params.tau < 1))
    throw Error("kernel: tau must lie in (0, 1), got " + std::to_string(params.tau));
  const int n = static_cast<int>(pairs.size());
  KernelResult result;
  result.eigenvector = Eigen::VectorXd::Zero(n);
  if (n == 0) return result;

  if (!(params.slack >= 0)) throw Error("kernel: slack must be >= 0");
  if (!(params.separation >= 0)) throw Error("kernel: separation must be >= 0");
  const double unit = 0.5 * (side_a.scale + side_b.scale);
  const double slack = params.slack * unit;
  const double sep = params.separation * unit;
  auto near = [&](int i, int j) {
    return sep > 0 && (geo_a(pairs[i].a, pairs[j].a) < sep || geo_b(pairs[i].b, pairs[j].b) < sep);
  };
  for (const FeaturePair& p : pairs)
    if (p.a < 0 || p.a >= geo_a.rows() || p.b < 0 || p.b >= geo_b.rows())
      throw Error("kernel: pair index out of range of the geodesic matrices");
  // M is mostly zeros (a pair agrees with few others at tau): kept as sparse
  // rows (CSR, columns ascending, the unit diagonal in its place), and
  // `ok(i, j)` = whether i and j may share a kernel (consistent at tau, not
  // too near), one byte a cell instead of a dense double matrix.
  auto cons = [&](int i, int j) {  // i < j, as consistency_matrix computes it
    return pair_consistency(geo_a(pairs[i].a, pairs[j].a), geo_b(pairs[i].b, pairs[j].b), slack);
  };
  std::vector<std::uint8_t> ok(static_cast<size_t>(n) * n, 0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      if (cons(i, j) < params.tau || near(i, j)) continue;
      ok[static_cast<size_t>(i) * n + j] = ok[static_cast<size_t>(j) * n + i] = 1;
    }
  std::vector<int> row_first(n + 1, 0), cols;
  std::vector<double> vals;
  for (int i = 0; i < n; ++i) {
    const std::uint8_t* oki = ok.data() + static_cast<size_t>(i) * n;
    for (int j = 0; j < n; ++j) {
      if (j == i) {
        cols.push_back(i);
        vals.push_back(1.0);
        continue;
      }
      if (!oki[j]) continue;
      const double cij = cons(std::min(i, j), std::max(i, j));
      cols.push_back(j);
      vals.push_back(params.weight == KernelWeight::Ratio ? cij : (cij - params.tau) / (1 - params.tau));
    }
    row_first[i + 1] = static_cast<int>(cols.size());
  }
  auto times_m = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd y(n);
    for (int i = 0; i < n; ++i) {
      double acc = 0;
      for (int k = row_first[i]; k < row_first[i + 1]; ++k) acc += vals[k] * x[cols[k]];
      y[i] = acc;
    }
    return y;
  };
  auto consistent = [&](int i, int j) { return ok[static_cast<size_t>(i) * n + j] != 0; };

  // Power iteration from the all-ones vector: M is non-negative with a
  // positive diagonal, so the iterates stay non-negative and converge to the
  // Perron vector (deterministic, no sign ambiguity).
  Eigen::VectorXd x = Eigen::VectorXd::Ones(n) / std::sqrt(static_cast<double>(n));
  int it = 0;
  for (; it < params.max_iterations; ++it) {
    Eigen::VectorXd y = times_m(x);
    y /= y.norm();
    const double change = (y - x).norm();
    x = y;
    if (change < params.tolerance) {
      ++it;
      break;
    }
  }
  result.eigenvector = x;
  result.eigenvalue = x.dot(times_m(x));
  result.iterations = it;

  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int i, int j) { return x[i] > x[j]; });
  // Greedy acceptance by decreasing eigenvector entry; run k forces the k-th
  // best pair first (the first pairs fix the map's orientation, so a bad
  // start cannot decide it), and the run that keeps the most pairs wins.
  const bool orient_on = orientation.enabled && bear_a.size() > 0 && bear_b.size() > 0;
  // Every test of a pair is a function of the pair and the kept set, which
  // only grows during a run. So a pair refused for a used point or a failed
  // consistency stays refused (`dead`), and one the orientation or observers
  // refused is refused again until the kept set grows (`refused_at`, the
  // kept size then): skipping those repeats leaves every run's result as it was.
  struct Run {
    std::vector<int> accepted;
    std::vector<char> used_a, used_b;
    ObserverCheck check;
    std::vector<char> dead;
    std::vector<int> refused_at;
  };
  const ObserverCheck blank(side_a, side_b, observers);  // copies share its read-only part
  auto new_run = [&]() {
    Run run{{}, std::vector<char>(geo_a.rows(), 0), std::vector<char>(geo_b.rows(), 0), blank,
            std::vector<char>(n, 0), std::vector<int>(n, -1)};
    return run;
  };
  auto try_add = [&](Run& run, int i) {
    if (run.dead[i]) return;
    if (run.used_a[pairs[i].a] || run.used_b[pairs[i].b]) {
      run.dead[i] = 1;
      return;
    }
    for (int k : run.accepted)
      if (!consistent(i, k)) {
        run.dead[i] = 1;
        return;
      }
    const int kept = static_cast<int>(run.accepted.size());
    if (run.refused_at[i] == kept) return;
    if (orient_on && run.accepted.size() >= 2) {
      std::vector<FeaturePair> kept_pairs;
      for (int k : run.accepted) kept_pairs.push_back(pairs[k]);
      if (orientation_rejects(orientation_votes(pairs[i], kept_pairs, bear_a, bear_b, orientation),
                              orientation)) {
        run.refused_at[i] = kept;
        return;
      }
    }
    if (orientation.enabled && run.check.available() && run.check.rejects(pairs[i])) {
      run.refused_at[i] = kept;
      return;
    }
    run.accepted.push_back(i);
    run.check.add(pairs[i]);
    run.used_a[pairs[i].a] = run.used_b[pairs[i].b] = 1;
  };
  // Passes over the order until one adds nothing: a pair refused while the
  // kernel was small (its orientation votes and observers few) is judged
  // again against the larger kernel.
  auto passes = [&](Run& run) {
    for (int pass = 0; pass < params.passes; ++pass) {
      const size_t before = run.accepted.size();
      for (int i : order) try_add(run, i);
      if (run.accepted.size() == before) break;
    }
  };
  // The first pairs of a run are accepted before the checks can judge them
  // (the orientation votes need two kept pairs, the observers min_kept): a
  // mirrored pair of symmetric points accepted first stays, and the run that
  // keeps it is the largest, since distances cannot tell it from the true
  // pair. So once the run is over, each of those pairs is judged against
  // the whole kernel (the others for the votes; the observers located from
  // the kernel itself), and the run is redone without the refused ones.
  auto early_refused = [&](Run& run) {
    std::vector<int> out;
    const int k = static_cast<int>(run.accepted.size());
    const bool observers_on = orientation.enabled && run.check.available();
    const int early = std::max(orient_on ? 2 : 0, observers_on ? observers.min_kept : 0);
    for (int t = 0; t < std::min(early, k); ++t) {
      const int i = run.accepted[t];
      bool refuse = false;
      if (orient_on && t < 2 && k >= 3) {
        std::vector<FeaturePair> others;
        for (int j : run.accepted)
          if (j != i) others.push_back(pairs[j]);
        refuse = orientation_rejects(orientation_votes(pairs[i], others, bear_a, bear_b, orientation), orientation);
      }
      if (!refuse && observers_on && t < observers.min_kept && k > observers.min_kept)
        refuse = run.check.rejects(pairs[i]);
      if (refuse) out.push_back(i);
    }
    return out;
  };
  auto greedy = [&](int first) {
    Run run = new_run();
    try_add(run, order[first]);
    passes(run);
    if (!params.rejudge) return run.accepted;
    const std::vector<int> drop = early_refused(run);
    if (drop.empty()) return run.accepted;
    Run again = new_run();
    for (int i : drop) again.dead[i] = 1;
    for (int i : run.accepted) try_add(again, i);
    passes(again);
    return again.accepted;
  };
  const int runs = std::max(1, std::min(params.restarts, n));
  std::vector<std::vector<int>> found, found_sorted;  // distinct kernels, in run order
  for (int r = 0; r < runs; ++r) {
    std::vector<int> acc = greedy(r);
    if (acc.size() > result.accepted.size()) result.accepted = acc;
    if (params.proposals > 0 && !acc.empty()) {
      std::vector<int> key = acc;
      std::sort(key.begin(), key.end());
      if (std::find(found_sorted.begin(), found_sorted.end(), key) == found_sorted.end()) {
        found_sorted.push_back(key);
        found.push_back(acc);
      }
    }
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const std::vector<int>& l, const std::vector<int>& r) { return l.size() > r.size(); });
  if (static_cast<int>(found.size()) > params.proposals) found.resize(params.proposals);
  result.proposals = found;
  std::vector<char> kept(n, 0);
  for (int i : result.accepted) kept[i] = 1;
  for (int i = 0; i < n; ++i)
    if (!kept[i]) result.rejected.push_back(i);
  return result;
}

}  // namespace pfc
