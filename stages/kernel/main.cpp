// pfc-kernel: the near-isometrically consistent kernel Σ2 ⊆ Σ1 (spectral
// method of Leordeanu & Hebert with greedy acceptance; see common/kernel.h).
// Output: pfc.matches with stage "sigma2"; every two of its pairs satisfy
// c_ij >= tau.
#include "kernel.h"
#include "matches.h"
#include "orientation_options.h"
#include "stage.h"

#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  pfc::Stage stage("kernel",
                   "Near-isometric kernel Σ2 of Σ1: c_ij = min of the two ratios of geodesic\n"
                   "distances between the pairs' points on S and S~; M_ij = w(c_ij) if c_ij >= tau\n"
                   "else 0, M_ii = 1; principal eigenvector by power iteration; greedy acceptance by\n"
                   "decreasing eigenvector entry of pairs consistent with all accepted ones.\n"
                   "Output: pfc.matches (stage sigma2, pairs in acceptance order, dropped pairs\n"
                   "under \"rejected\").",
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
    const pfc::KernelResult res = pfc::extract_kernel(pairs, m.a, m.b, params, orient, observers);
    std::vector<pfc::MatchPair> kept, dropped;
    for (int i : res.accepted) {
      kept.push_back(pool[i]);
      kept.back().score = res.eigenvector[i];
    }
    for (int i : res.rejected) {
      dropped.push_back(pool[i]);
      dropped.back().score = res.eigenvector[i];
    }
    pfc::json pj{{"tau", params.tau},
                       {"weight", pfc::to_string(params.weight)},
                       {"diagonal", 1.0},
                       {"max_iterations", params.max_iterations},
                       {"tolerance", params.tolerance},
                       {"alternatives", use_alternatives},
                       {"restarts", params.restarts},
                       {"passes", params.passes},
                       {"separation", params.separation},
                       {"slack", params.slack},
};
    pfc::add_orientation_params(pj, orient);
    pfc::add_observer_params(pj, observers);
    m.stage = "sigma2";
    m.pairs = kept;
    m.rejected = dropped;
    m.history["kernel"] = pj;
    m.summary = pfc::json{{"n_input_pairs", pairs.size()},
                          {"n_pairs", kept.size()},
                          {"n_rejected", dropped.size()},
                          {"eigenvalue", res.eigenvalue},
                          {"power_iterations", res.iterations}};
    pfc::write_matches(output, m, stage.producer(pj));
    stage.log(std::to_string(kept.size()) + " of " + std::to_string(pairs.size()) +
              " pairs kept at tau = " + std::to_string(params.tau));
  });
}
