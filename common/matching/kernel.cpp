#include "matching/kernel.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <utility>

#include "core/error.h"
#include "core/parallel.h"
#include "matching/distinct.h"
#include "matching/orientation_options.h"

namespace pfc {

namespace {

void check_pair_indices(const std::vector<FeaturePair>& pairs, const Eigen::MatrixXd& geo_a,
                        const Eigen::MatrixXd& geo_b) {
  for (const FeaturePair& p : pairs)
    if (p.a < 0 || p.a >= geo_a.rows() || p.b < 0 || p.b >= geo_b.rows())
      throw Error("kernel: pair index out of range of the geodesic matrices");
}

}  // namespace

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
  check_pair_indices(pairs, geo_a, geo_b);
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

namespace {

// The part of M every weight shares: `ok`, whether two pairs may share a
// kernel (consistent at tau, not too near), one bit a cell, and the upper
// triangle of M's sparse pattern (CSR, columns ascending) with c_ij of each
// stored entry. M is mostly zeros: a pair agrees with a fraction of the
// others at tau.
struct ConsistencyPattern {
  int n = 0;                        // pairs
  int words = 0;                    // 64-bit words a row of ok
  std::vector<std::uint64_t> ok;    // n x words, bit j of row i: (i, j) consistent; 0 on the diagonal
  std::vector<int> upper_first;     // n + 1 entries: row i's entries j > i are [upper_first[i], upper_first[i+1])
  std::vector<int> cols;            // column j of each stored (i, j), i < j
  std::vector<double> c;            // c_ij of each stored (i, j)

  const std::uint64_t* ok_row(int i) const { return ok.data() + static_cast<size_t>(i) * words; }
};

// M of one weight over the shared pattern (M_ii = 1).
struct Consistency {
  const ConsistencyPattern* p = nullptr;
  int n = 0;
  bool own = false;                           // M_ij in own_vals (else the pattern's c)
  std::vector<double> own_vals;               // M_ij of each stored (i, j), i < j, when own

  // M_ij of each stored (i, j), i < j. Looked up on use, not kept as a
  // pointer: a Consistency is returned and moved by value.
  const std::vector<double>& vals() const { return own ? own_vals : p->c; }

  // M x. Row i of M x is summed in the order of its columns, ascending, the
  // diagonal in its place (as a full CSR row product would): the entries
  // j < i arrive from the rows before (scattered while those are visited,
  // i.e. by ascending j), then the diagonal, then the upper entries.
  Eigen::VectorXd times(const Eigen::VectorXd& x) const {
    Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
    const int* cols = p->cols.data();
    const double* v = vals().data();
    for (int i = 0; i < n; ++i) {
      double acc = y[i] + x[i];  // (M_ii = 1: 1 * x_i is x_i)
      const double xi = x[i];
      for (int k = p->upper_first[i]; k < p->upper_first[i + 1]; ++k) {
        const int j = cols[k];
        acc += v[k] * x[j];
        y[j] += v[k] * xi;
      }
      y[i] = acc;
    }
    return y;
  }
};

// The pattern of `pairs` at `tau`; `slack` and `sep` in mesh units (sep 0:
// no separation). c_ij is computed once, for i < j (as consistency_matrix does).
ConsistencyPattern build_pattern(const std::vector<FeaturePair>& pairs, const Eigen::MatrixXd& geo_a,
                                 const Eigen::MatrixXd& geo_b, double tau, double slack, double sep) {
  const int n = static_cast<int>(pairs.size());
  ConsistencyPattern m;
  m.n = n;
  m.words = (n + 63) / 64;
  m.ok.assign(static_cast<size_t>(n) * m.words, 0);
  m.upper_first.assign(n + 1, 0);
  // Room for every (i, j): only the pages written are ever touched.
  const size_t most = static_cast<size_t>(n) * (n - 1) / 2;
  m.cols.reserve(most);
  m.c.reserve(most);
  for (int i = 0; i < n; ++i) {
    const int ai = pairs[i].a, bi = pairs[i].b;
    std::uint64_t* oki = m.ok.data() + static_cast<size_t>(i) * m.words;
    for (int j = i + 1; j < n; ++j) {
      const double d_a = geo_a(ai, pairs[j].a), d_b = geo_b(bi, pairs[j].b);
      const double cij = pair_consistency(d_a, d_b, slack);
      if (cij < tau || (sep > 0 && (d_a < sep || d_b < sep))) continue;
      oki[j >> 6] |= std::uint64_t{1} << (j & 63);
      m.ok[static_cast<size_t>(j) * m.words + (i >> 6)] |= std::uint64_t{1} << (i & 63);
      m.cols.push_back(j);
      m.c.push_back(cij);
    }
    m.upper_first[i + 1] = static_cast<int>(m.cols.size());
  }
  return m;
}

// M for `weight` on pattern `p` (tau as the pattern's).
Consistency weigh(const ConsistencyPattern& p, KernelWeight weight, double tau) {
  Consistency m;
  m.p = &p;
  m.n = p.n;
  if (weight == KernelWeight::Ratio) {
    return m;
  }
  m.own_vals.resize(p.c.size());
  for (size_t k = 0; k < p.c.size(); ++k) m.own_vals[k] = (p.c[k] - tau) / (1 - tau);
  m.own = true;
  return m;
}

// Power iteration from the all-ones vector: M is non-negative with a
// positive diagonal, so the iterates stay non-negative and converge to the
// Perron vector (deterministic, no sign ambiguity). Fills the eigenvector,
// eigenvalue and iterations of `result`.
void principal_eigenvector(const Consistency& m, const KernelParams& params, KernelResult& result) {
  Eigen::VectorXd x = Eigen::VectorXd::Ones(m.n) / std::sqrt(static_cast<double>(m.n));
  int it = 0;
  for (; it < params.max_iterations; ++it) {
    Eigen::VectorXd y = m.times(x);
    y /= y.norm();
    const double change = (y - x).norm();
    x = y;
    if (change < params.tolerance) {
      ++it;
      break;
    }
  }
  result.eigenvector = x;
  result.eigenvalue = x.dot(m.times(x));
  result.iterations = it;
}

// Greedy acceptance by decreasing eigenvector entry; run k forces the k-th
// best pair first (the first pairs fix the map's orientation, so a bad
// start cannot decide it), and the run that keeps the most pairs wins.
//
// Every test of a pair is a function of the pair and the kept set, which
// only grows during a run. So a pair refused for a used point or a failed
// consistency stays refused (`dead`; a pair inconsistent with a kept one is
// marked dead when that one is kept), and one the orientation or observers
// refused is refused again until the kept set grows (`refused_at`, the
// kept size then): skipping those repeats leaves every run's result as it was.
class GreedyKernel {
 public:
  struct Run {
    std::vector<int> accepted;
    std::vector<FeaturePair> kept;  // pairs_[accepted[t]]
    std::vector<char> used_a, used_b;
    ObserverCheck check;
    std::vector<std::uint64_t> dead;  // bit i: pair i refused for good (a used point, inconsistent)
    std::vector<int> refused_at;
    // The orientation votes of each pair against kept[0, votes_upto[i]) (0: none yet).
    std::vector<OrientationVotes> votes;
    std::vector<int> votes_upto;
  };
  // The runs of one thread, their storage reused from run to run.
  struct Workspace {
    std::vector<Run> runs;  // 0: the run, 1: its redo (rejudge)
  };

  GreedyKernel(const std::vector<FeaturePair>& pairs, const Consistency& m, std::vector<int> order,
               const Eigen::MatrixXd& bear_a, const Eigen::MatrixXd& bear_b, int n_a, int n_b,
               const FeatureSide& side_a, const FeatureSide& side_b, const KernelParams& params,
               const OrientationParams& orientation, const ObserverParams& observers)
      : pairs_(pairs), m_(m), order_(std::move(order)), bear_a_(bear_a), bear_b_(bear_b), n_a_(n_a),
        n_b_(n_b), params_(params), orientation_(orientation), observers_(observers),
        orient_on_(orientation.enabled && bear_a.size() > 0 && bear_b.size() > 0),
        blank_(side_a, side_b, observers) {}

  // The kernel of the run that first accepts order[first], in acceptance order.
  std::vector<int> run(int first, Workspace& ws) const {
    while (ws.runs.size() < 2) ws.runs.push_back(new_run());
    Run& run = ws.runs[0];
    reset(run);
    try_add(run, order_[first]);
    passes(run);
    if (!params_.rejudge) return run.accepted;
    const std::vector<int> drop = early_refused(run);
    if (drop.empty()) return run.accepted;
    Run& again = ws.runs[1];
    reset(again);
    for (int i : drop) kill(again, i);
    for (int i : run.accepted) try_add(again, i);
    passes(again);
    return again.accepted;
  }

 private:
  Run new_run() const {
    Run run{{}, {}, std::vector<char>(n_a_, 0), std::vector<char>(n_b_, 0), blank_,
            std::vector<std::uint64_t>(m_.p->words, 0), std::vector<int>(m_.n, -1),
            std::vector<OrientationVotes>(m_.n), std::vector<int>(m_.n, 0)};
    return run;
  }

  static void reset(Run& run) {
    run.accepted.clear();
    run.kept.clear();
    std::fill(run.used_a.begin(), run.used_a.end(), 0);
    std::fill(run.used_b.begin(), run.used_b.end(), 0);
    run.check.clear();
    std::fill(run.dead.begin(), run.dead.end(), 0);
    std::fill(run.refused_at.begin(), run.refused_at.end(), -1);
    std::fill(run.votes_upto.begin(), run.votes_upto.end(), 0);
  }

  static bool is_dead(const Run& run, int i) { return (run.dead[i >> 6] >> (i & 63)) & 1; }
  static void kill(Run& run, int i) { run.dead[i >> 6] |= std::uint64_t{1} << (i & 63); }

  void try_add(Run& run, int i) const {
    if (is_dead(run, i)) return;
    if (run.used_a[pairs_[i].a] || run.used_b[pairs_[i].b]) {
      kill(run, i);
      return;
    }
    // (consistent with every kept pair: an inconsistent one is dead)
    const int kept = static_cast<int>(run.accepted.size());
    if (run.refused_at[i] == kept) return;
    if (orient_on_ && run.accepted.size() >= 2) {
      // orientation_votes(pairs_[i], run.kept), from the new kept pairs only.
      OrientationVotes& v = run.votes[i];
      if (run.votes_upto[i] == 0) v = OrientationVotes();
      const OrientationVotes more =
          orientation_votes_from(pairs_[i], run.kept, run.votes_upto[i], bear_a_, bear_b_, orientation_);
      v.agree += more.agree;
      v.disagree += more.disagree;
      run.votes_upto[i] = kept;
      if (orientation_rejects(v, orientation_)) {
        run.refused_at[i] = kept;
        return;
      }
    }
    if (orientation_.enabled && run.check.available() && run.check.rejects(pairs_[i])) {
      run.refused_at[i] = kept;
      return;
    }
    run.accepted.push_back(i);
    run.kept.push_back(pairs_[i]);
    run.check.add(pairs_[i]);
    run.used_a[pairs_[i].a] = run.used_b[pairs_[i].b] = 1;
    const std::uint64_t* ok = m_.p->ok_row(i);
    std::uint64_t* dead = run.dead.data();
    for (int w = 0; w < m_.p->words; ++w) dead[w] |= ~ok[w];
  }

  // Passes over the order until one adds nothing: a pair refused while the
  // kernel was small (its orientation votes and observers few) is judged
  // again against the larger kernel.
  void passes(Run& run) const {
    for (int pass = 0; pass < params_.passes; ++pass) {
      const size_t before = run.accepted.size();
      for (int i : order_) try_add(run, i);
      if (run.accepted.size() == before) break;
    }
  }

  // The first pairs of a run are accepted before the checks can judge them
  // (the orientation votes need two kept pairs, the observers min_kept): a
  // mirrored pair of symmetric points accepted first stays, and the run that
  // keeps it is the largest, since distances cannot tell it from the true
  // pair. So once the run is over, each of those pairs is judged against
  // the whole kernel (the others for the votes; the observers located from
  // the kernel itself), and the run is redone without the refused ones.
  std::vector<int> early_refused(Run& run) const {
    std::vector<int> out;
    const int k = static_cast<int>(run.accepted.size());
    const bool observers_on = orientation_.enabled && run.check.available();
    const int early = std::max(orient_on_ ? 2 : 0, observers_on ? observers_.min_kept : 0);
    for (int t = 0; t < std::min(early, k); ++t) {
      const int i = run.accepted[t];
      bool refuse = false;
      if (orient_on_ && t < 2 && k >= 3) {
        std::vector<FeaturePair> others;
        for (int j : run.accepted)
          if (j != i) others.push_back(pairs_[j]);
        refuse = orientation_rejects(orientation_votes(pairs_[i], others, bear_a_, bear_b_, orientation_),
                                     orientation_);
      }
      if (!refuse && observers_on && t < observers_.min_kept && k > observers_.min_kept)
        refuse = run.check.rejects(pairs_[i]);
      if (refuse) out.push_back(i);
    }
    return out;
  }

  const std::vector<FeaturePair>& pairs_;
  const Consistency& m_;
  const std::vector<int> order_;  // pair indices by decreasing eigenvector entry (ties: lower first)
  const Eigen::MatrixXd& bear_a_;
  const Eigen::MatrixXd& bear_b_;
  const int n_a_, n_b_;  // feature points on S and S~
  const KernelParams& params_;
  const OrientationParams& orientation_;
  const ObserverParams& observers_;
  const bool orient_on_;
  const ObserverCheck blank_;  // copies share its read-only part
};

// The pair indices by decreasing x (ties: lower index first).
std::vector<int> by_decreasing(const Eigen::VectorXd& x) {
  std::vector<int> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int i, int j) { return x[i] > x[j]; });
  return order;
}

// The greedy runs' kernels (run 0 .. restarts-1, at most n) combined: the
// largest into result.accepted (ties: first run), the distinct ones into
// result.proposals (by decreasing size, ties: earlier run; at most
// params.proposals).
void combine_runs(std::vector<std::vector<int>> kernels, const KernelParams& params, KernelResult& result) {
  std::vector<std::vector<int>> found;  // distinct kernels, in run order
  DistinctSets<int> seen;
  for (std::vector<int>& acc : kernels) {
    if (acc.size() > result.accepted.size()) result.accepted = acc;
    if (params.proposals > 0 && !acc.empty() && seen.insert(acc)) found.push_back(std::move(acc));
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const std::vector<int>& l, const std::vector<int>& r) { return l.size() > r.size(); });
  if (static_cast<int>(found.size()) > params.proposals) found.resize(params.proposals);
  result.proposals = std::move(found);
}

// extract_kernel for each of `runs` (KernelParams that differ in weight only:
// the pattern of M is shared), the greedy runs of all on `threads` threads
// (the result does not depend on their number).
std::vector<KernelResult> extract_kernels(const std::vector<FeaturePair>& pairs, const Eigen::MatrixXd& geo_a,
                                          const Eigen::MatrixXd& geo_b, const Eigen::MatrixXd& bear_a,
                                          const Eigen::MatrixXd& bear_b, const FeatureSide& side_a,
                                          const FeatureSide& side_b, const std::vector<KernelParams>& runs,
                                          const OrientationParams& orientation,
                                          const ObserverParams& observers, int threads) {
  std::vector<KernelResult> results(runs.size());
  if (runs.empty()) return results;
  const KernelParams& first = runs.front();
  if (!(first.tau > 0 && first.tau < 1))
    throw Error("kernel: tau must lie in (0, 1), got " + std::to_string(first.tau));
  const int n = static_cast<int>(pairs.size());
  for (KernelResult& r : results) r.eigenvector = Eigen::VectorXd::Zero(n);
  if (n == 0) return results;
  if (!(first.slack >= 0)) throw Error("kernel: slack must be >= 0");
  if (!(first.separation >= 0)) throw Error("kernel: separation must be >= 0");
  for (const KernelParams& r : runs)
    if (r.tau != first.tau || r.slack != first.slack || r.separation != first.separation)
      throw Error("kernel: runs sharing M must share tau, slack and separation");
  check_pair_indices(pairs, geo_a, geo_b);
  const double unit = 0.5 * (side_a.scale + side_b.scale);
  const ConsistencyPattern pattern =
      build_pattern(pairs, geo_a, geo_b, first.tau, first.slack * unit, first.separation * unit);
  std::vector<Consistency> ms;
  std::vector<GreedyKernel> greedy;
  ms.reserve(runs.size());
  greedy.reserve(runs.size());
  for (size_t w = 0; w < runs.size(); ++w) {
    ms.push_back(weigh(pattern, runs[w].weight, runs[w].tau));
    principal_eigenvector(ms.back(), runs[w], results[w]);
    greedy.emplace_back(pairs, ms.back(), by_decreasing(results[w].eigenvector), bear_a, bear_b,
                        static_cast<int>(geo_a.rows()), static_cast<int>(geo_b.rows()), side_a, side_b,
                        runs[w], orientation, observers);
  }
  // Every (run, restart) is independent: job = its index in run-major order.
  std::vector<int> restarts(runs.size());
  std::vector<size_t> job_first(runs.size() + 1, 0);
  for (size_t w = 0; w < runs.size(); ++w) {
    restarts[w] = std::max(1, std::min(runs[w].restarts, n));
    job_first[w + 1] = job_first[w] + static_cast<size_t>(restarts[w]);
  }
  const size_t jobs = job_first.back();
  std::vector<std::vector<int>> kernels(jobs);
  const int workers = worker_threads(threads, jobs);
  parallel_strided(static_cast<size_t>(workers), workers, [&](std::size_t t) {
    GreedyKernel::Workspace ws;
    size_t w = 0;
    for (size_t job = t; job < jobs; job += static_cast<size_t>(workers)) {
      while (job >= job_first[w + 1]) ++w;
      kernels[job] = greedy[w].run(static_cast<int>(job - job_first[w]), ws);
    }
  });
  for (size_t w = 0; w < runs.size(); ++w) {
    KernelResult& result = results[w];
    combine_runs(std::vector<std::vector<int>>(kernels.begin() + job_first[w], kernels.begin() + job_first[w + 1]),
                 runs[w], result);
    std::vector<char> kept(n, 0);
    for (int i : result.accepted) kept[i] = 1;
    for (int i = 0; i < n; ++i)
      if (!kept[i]) result.rejected.push_back(i);
  }
  return results;
}

}  // namespace

KernelResult extract_kernel(const std::vector<FeaturePair>& pairs, const Eigen::MatrixXd& geo_a,
                            const Eigen::MatrixXd& geo_b, const Eigen::MatrixXd& bear_a,
                            const Eigen::MatrixXd& bear_b, const FeatureSide& side_a,
                            const FeatureSide& side_b, const KernelParams& params,
                            const OrientationParams& orientation, const ObserverParams& observers) {
  return extract_kernels(pairs, geo_a, geo_b, bear_a, bear_b, side_a, side_b, {params}, orientation, observers,
                         1)
      .front();
}

json to_json(const KernelStageParams& params) {
  const KernelParams& k = params.kernel;
  std::vector<std::string> weights;
  for (KernelWeight w : params.proposal_weights) weights.push_back(to_string(w));
  json pj{{"tau", k.tau},
          {"weight", to_string(k.weight)},
          {"diagonal", 1.0},
          {"max_iterations", k.max_iterations},
          {"tolerance", k.tolerance},
          {"alternatives", params.use_alternatives},
          {"restarts", k.restarts},
          {"rejudge", k.rejudge},
          {"passes", k.passes},
          {"separation", k.separation},
          {"slack", k.slack},
          {"proposals", k.proposals},
          {"proposal_weights", weights}};
  add_orientation_params(pj, params.orientation);
  add_observer_params(pj, params.observers);
  return pj;
}

namespace {

// The main run (params.kernel) and, when proposals are asked for, one run for
// each other weight of params.proposal_weights (in their order, no repeats).
std::vector<KernelParams> kernel_runs(const KernelStageParams& params) {
  std::vector<KernelParams> runs{params.kernel};
  if (params.kernel.proposals <= 0) return runs;
  for (KernelWeight w : params.proposal_weights) {
    bool seen = false;
    for (const KernelParams& r : runs) seen = seen || r.weight == w;
    if (seen) continue;
    runs.push_back(params.kernel);
    runs.back().weight = w;
  }
  return runs;
}

// The pool's pairs `indices`, each scored by its entry of `eigenvector`.
std::vector<MatchPair> scored(const std::vector<MatchPair>& pool, const std::vector<int>& indices,
                              const Eigen::VectorXd& eigenvector) {
  std::vector<MatchPair> out;
  out.reserve(indices.size());
  for (int i : indices) {
    out.push_back(pool[i]);
    out.back().score = eigenvector[i];
  }
  return out;
}

}  // namespace

Matches run_kernel(Matches m, const KernelStageParams& params) {
  // The kernel chooses among the assignment and its alternatives.
  std::vector<MatchPair> pool = m.pairs;
  if (params.use_alternatives) pool.insert(pool.end(), m.alternatives.begin(), m.alternatives.end());
  std::vector<FeaturePair> pairs;
  for (const MatchPair& p : pool) pairs.push_back(p.pair);
  // The runs are independent: on threads, same result on any thread count.
  const std::vector<KernelParams> runs = kernel_runs(params);
  const std::vector<KernelResult> results =
      extract_kernels(pairs, m.a.geodesics, m.b.geodesics, m.a.bearings, m.b.bearings, m.a, m.b, runs,
                      params.orientation, params.observers, params.threads);
  const KernelResult& main_run = results.front();
  // Proposals: the main run's distinct kernels, then those of the other
  // weights that are new.
  m.proposals.clear();
  DistinctSets<int> seen;
  if (params.kernel.proposals > 0)
    for (const KernelResult& r : results)
      for (const std::vector<int>& k : r.proposals)
        if (seen.insert(k)) m.proposals.push_back(scored(pool, k, r.eigenvector));
  m.stage = "sigma2";
  m.pairs = scored(pool, main_run.accepted, main_run.eigenvector);
  m.rejected = scored(pool, main_run.rejected, main_run.eigenvector);
  m.history["kernel"] = to_json(params);
  m.summary = json{{"n_input_pairs", pairs.size()},
                   {"n_pairs", m.pairs.size()},
                   {"n_rejected", m.rejected.size()},
                   {"n_proposals", m.proposals.size()},
                   {"eigenvalue", main_run.eigenvalue},
                   {"power_iterations", main_run.iterations}};
  return m;
}

}  // namespace pfc
