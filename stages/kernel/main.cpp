// pfc-kernel: the near-isometrically consistent kernel Σ2 ⊆ Σ1 (spectral
// method of Leordeanu & Hebert with greedy acceptance; see common/matching/kernel.h).
// Output: pfc.matches with stage "sigma2"; every two of its pairs satisfy
// c_ij >= tau.
#include <string>
#include <vector>

#include "core/stage.h"
#include "io/matches.h"
#include "matching/kernel.h"
#include "matching/orientation_options.h"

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
  pfc::KernelStageParams params;
  pfc::KernelParams& k = params.kernel;
  stage.add_input(input, "pfc.matches (sigma1, from pfc-assign)");
  stage.add_output(output, "pfc.matches (sigma2)");
  stage.app().add_option("--tau", k.tau,
                         "REAL in (0, 1): stretching tolerance; pairs i, j consistent iff c_ij >= tau")
      ->capture_default_str()->check(pfc::open_unit_interval());
  stage.app().add_option("--weight", weight,
                         "entry of M for c_ij >= tau: ratio (c_ij) | linear ((c_ij - tau)/(1 - tau))")
      ->capture_default_str()->check(CLI::IsMember({"ratio", "linear"}));
  stage.app().add_option("--max-iterations", k.max_iterations,
                         "INT >= 1: power-iteration limit")
      ->capture_default_str()->check(CLI::Range(1, 100000000));
  stage.app().add_flag("--alternatives,!--no-alternatives", params.use_alternatives,
                       "choose among the assignment and the alternatives pfc-assign listed")
      ->capture_default_str();
  stage.app().add_flag("--rejudge,!--no-rejudge", k.rejudge,
                       "judge each run's first pairs, accepted before the orientation and observer\n"
                       "checks could judge them, against the run's whole kernel; redo the run without\n"
                       "those refused (off by default: it helps clean pairs and hurts degraded ones)")
      ->capture_default_str();
  stage.app().add_option("--restarts", k.restarts,
                         "INT >= 1: greedy runs from the best pairs; the largest kernel wins")
      ->capture_default_str()->check(CLI::Range(1, 100000));
  stage.app().add_option("--passes", k.passes,
                         "INT >= 1: greedy passes over the pairs per run, until one adds nothing")
      ->capture_default_str()->check(CLI::Range(1, 1000));
  stage.app().add_option("--separation", k.separation,
                         "REAL >= 0, fraction of s: pairs whose points lie closer than this on either\n"
                         "mesh give each other no support and at most one of them is kept (0: off)")
      ->capture_default_str()->check(CLI::Range(0.0, 10.0));
  stage.app().add_option("--slack", k.slack,
                         "REAL >= 0, fraction of s: delta added to both distances of c_ij (absorbs the\n"
                         "placement error of nearly coincident feature points)")
      ->capture_default_str()->check(CLI::Range(0.0, 10.0));
  stage.app().add_option("--proposals", k.proposals,
                         "INT >= 0: also list this many distinct kernels of the greedy runs per weight\n"
                         "(largest first) under \"proposals\", for pfc-complete to choose the best\n"
                         "verified one; 0 = none")
      ->capture_default_str()->check(CLI::Range(0, 100000));
  std::vector<std::string> proposal_weights{"ratio", "linear"};
  stage.app().add_option("--proposal-weights", proposal_weights,
                         "the weights of M whose kernels are proposed (the --weight run's first)")
      ->capture_default_str()->check(CLI::IsMember({"ratio", "linear"}))->delimiter(',');
  stage.app().add_option("--threads", params.threads,
                         "INT >= 0: threads for the runs of the proposal weights, 0 = all cores (does not\n"
                         "change the output)")
      ->capture_default_str()->check(CLI::Range(0, 1024));
  pfc::add_orientation_options(stage.app(), params.orientation);
  pfc::add_observer_options(stage.app(), params.observers);
  return stage.run([&] {
    k.weight = pfc::parse_kernel_weight(weight);
    params.proposal_weights.clear();
    for (const std::string& w : proposal_weights) params.proposal_weights.push_back(pfc::parse_kernel_weight(w));
    const pfc::Matches m = pfc::run_kernel(pfc::read_matches(input, "sigma1"), params);
    pfc::write_matches(output, m, stage.producer(pfc::to_json(params)));
    stage.log(std::to_string(m.pairs.size()) + " of " + std::to_string(m.summary["n_input_pairs"].get<size_t>()) +
              " pairs kept at tau = " + std::to_string(k.tau));
  });
}
