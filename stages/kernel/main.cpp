// pfc-kernel: the near-isometrically consistent kernel Σ2 ⊆ Σ1 (spectral
// method of Leordeanu & Hebert with greedy acceptance; see common/matching/kernel.h).
// Output: pfc.matches with stage "sigma2"; every two of its pairs satisfy
// c_ij >= tau.
#include "matching/kernel.h"
#include "io/matches.h"
#include "matching/orientation_options.h"
#include "core/parallel.h"
#include "core/stage.h"

#include <algorithm>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  pfc::Stage stage("kernel",
                   "Near-isometric kernel Σ2 of Σ1: c_ij = min of the two ratios of geodesic\n"
                   "distances between the pairs' points on S and S~; M_ij = w(c_ij) if c_ij >= tau\n"
                   "else 0, M_ii = 1; principal eigenvector by power iteration; greedy acceptance by\n"
                   "decreasing eigenvector entry of pairs consistent with all accepted ones.\n"
                   "Output: pfc.matches (stage sigma2, pairs in acceptance order, dropped pairs\n"
                   "under \"rejected\", other distinct kernels under \"proposals\").",
                   argc, argv);
  std::string input = "-", output = "-", weight = "ratio";
  pfc::KernelParams params;
  stage.add_input(input, "pfc.matches (sigma1, from pfc-assign)");
  stage.add_output(output, "pfc.matches (sigma2)");
  stage.app().add_option("--tau", params.tau,
                         "REAL in (0, 1): stretching tolerance; pairs i, j consistent iff c_ij >= tau")
      ->capture_default_str()->check(pfc::open_unit_interval());
  stage.app().add_option("--weight", weight,
                         "entry of M for c_ij >= tau: ratio (c_ij) | linear ((c_ij - tau)/(1 - tau))")
      ->capture_default_str()->check(CLI::IsMember({"ratio", "linear"}));
  stage.app().add_option("--max-iterations", params.max_iterations,
                         "INT >= 1: power-iteration limit")
      ->capture_default_str()->check(CLI::Range(1, 100000000));
  pfc::OrientationParams orient;
  bool use_alternatives = true;
  stage.app().add_flag("--alternatives,!--no-alternatives", use_alternatives,
                       "choose among the assignment and the alternatives pfc-assign listed")
      ->capture_default_str();
  stage.app().add_flag("--rejudge,!--no-rejudge", params.rejudge,
                       "judge each run's first pairs, accepted before the orientation and observer\n"
                       "checks could judge them, against the run's whole kernel; redo the run without\n"
                       "those refused (off by default: it helps clean pairs and hurts degraded ones)")
      ->capture_default_str();
  stage.app().add_option("--restarts", params.restarts,
                         "INT >= 1: greedy runs from the best pairs; the largest kernel wins")
      ->capture_default_str()->check(CLI::Range(1, 100000));
  stage.app().add_option("--passes", params.passes,
                         "INT >= 1: greedy passes over the pairs per run, until one adds nothing")
      ->capture_default_str()->check(CLI::Range(1, 1000));
  stage.app().add_option("--separation", params.separation,
                         "REAL >= 0, fraction of s: pairs whose points lie closer than this on either\n"
                         "mesh give each other no support and at most one of them is kept (0: off)")
      ->capture_default_str()->check(CLI::Range(0.0, 10.0));
  stage.app().add_option("--slack", params.slack,
                         "REAL >= 0, fraction of s: delta added to both distances of c_ij (absorbs the\n"
                         "placement error of nearly coincident feature points)")
      ->capture_default_str()->check(CLI::Range(0.0, 10.0));
  stage.app().add_option("--proposals", params.proposals,
                         "INT >= 0: also list this many distinct kernels of the greedy runs per weight\n"
                         "(largest first) under \"proposals\", for pfc-complete to choose the best\n"
                         "verified one; 0 = none")
      ->capture_default_str()->check(CLI::Range(0, 100000));
  std::vector<std::string> proposal_weights{"ratio", "linear"};
  stage.app().add_option("--proposal-weights", proposal_weights,
                         "the weights of M whose kernels are proposed (the --weight run's first)")
      ->capture_default_str()->check(CLI::IsMember({"ratio", "linear"}))->delimiter(',');
  int threads = 0;
  stage.app().add_option("--threads", threads,
                         "INT >= 0: threads for the runs of the proposal weights, 0 = all cores (does not\n"
                         "change the output)")
      ->capture_default_str()->check(CLI::Range(0, 1024));
  pfc::add_orientation_options(stage.app(), orient);
  pfc::ObserverParams observers;
  pfc::add_observer_options(stage.app(), observers);
  return stage.run([&] {
    if (!(params.tau > 0 && params.tau < 1)) throw pfc::Error("--tau must lie in (0, 1)");
    params.weight = pfc::parse_kernel_weight(weight);
    pfc::Matches m = pfc::read_matches(input, "sigma1");
    std::vector<pfc::FeaturePair> pairs;
    // The kernel chooses among the assignment and its alternatives.
    std::vector<pfc::MatchPair> pool = m.pairs;
    if (use_alternatives) pool.insert(pool.end(), m.alternatives.begin(), m.alternatives.end());
    for (const pfc::MatchPair& p : pool) pairs.push_back(p.pair);
    // The main run (--weight) and, for the proposals, one run per other weight,
    // on threads (each run is independent; same result on any thread count).
    std::vector<pfc::KernelParams> runs{params};
    if (params.proposals > 0)
      for (const std::string& w : proposal_weights) {
        pfc::KernelParams other = params;
        other.weight = pfc::parse_kernel_weight(w);
        bool seen = false;
        for (const pfc::KernelParams& r : runs) seen = seen || r.weight == other.weight;
        if (!seen) runs.push_back(other);
      }
    std::vector<pfc::KernelResult> results(runs.size());
    pfc::parallel_strided(runs.size(), pfc::worker_threads(threads, runs.size()), [&](std::size_t i) {
      results[i] = pfc::extract_kernel(pairs, m.a, m.b, runs[i], orient, observers);
    });
    const pfc::KernelResult& res = results.front();
    std::vector<pfc::MatchPair> kept, dropped;
    for (int i : res.accepted) {
      kept.push_back(pool[i]);
      kept.back().score = res.eigenvector[i];
    }
    for (int i : res.rejected) {
      dropped.push_back(pool[i]);
      dropped.back().score = res.eigenvector[i];
    }
    // Proposals: the main run's distinct kernels, then those of the other
    // weights that are new.
    std::vector<std::vector<int>> keys;
    auto propose = [&](const pfc::KernelResult& r) {
      for (const std::vector<int>& k : r.proposals) {
        std::vector<int> key = k;
        std::sort(key.begin(), key.end());
        if (std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
        keys.push_back(key);
        std::vector<pfc::MatchPair> prop;
        for (int i : k) {
          prop.push_back(pool[i]);
          prop.back().score = r.eigenvector[i];
        }
        m.proposals.push_back(prop);
      }
    };
    m.proposals.clear();
    if (params.proposals > 0)
      for (const pfc::KernelResult& r : results) propose(r);
    pfc::json pj{{"tau", params.tau},
                       {"weight", pfc::to_string(params.weight)},
                       {"diagonal", 1.0},
                       {"max_iterations", params.max_iterations},
                       {"tolerance", params.tolerance},
                       {"alternatives", use_alternatives},
                       {"restarts", params.restarts},
                       {"rejudge", params.rejudge},
                       {"passes", params.passes},
                       {"separation", params.separation},
                       {"slack", params.slack},
                       {"proposals", params.proposals},
                       {"proposal_weights", proposal_weights}};
    pfc::add_orientation_params(pj, orient);
    pfc::add_observer_params(pj, observers);
    m.stage = "sigma2";
    m.pairs = kept;
    m.rejected = dropped;
    m.history["kernel"] = pj;
    m.summary = pfc::json{{"n_input_pairs", pairs.size()},
                          {"n_pairs", kept.size()},
                          {"n_rejected", dropped.size()},
                          {"n_proposals", m.proposals.size()},
                          {"eigenvalue", res.eigenvalue},
                          {"power_iterations", res.iterations}};
    pfc::write_matches(output, m, stage.producer(pj));
    stage.log(std::to_string(kept.size()) + " of " + std::to_string(pairs.size()) +
              " pairs kept at tau = " + std::to_string(params.tau));
  });
}
