// pfc-complete: the final correspondences Σ3 = Σ2 plus symmetric nearest
// neighbours among the rejected feature points, by feature vectors with
// respect to the matched points of Σ2 (see common/matching/complete.h).
// Then the leave-one-out verification (common/matching/verification.h) drops the pairs
// the others contradict; they are listed under "rejected". With --select (the
// default) the same is done for every kernel the kernel stage proposed, and
// Σ3 is the result of Σ2 unless a proposal ends with clearly more pairs, or
// Σ2's is unverified and a proposal's is not (common/matching/selection.h).
// Output: pfc.matches with stage "sigma3"; added pairs have origin "completion".
#include <string>

#include "matching/complete.h"
#include "io/matches.h"
#include "matching/orientation_options.h"
#include "matching/selection.h"
#include "core/stage.h"
#include "matching/verification.h"

int main(int argc, char** argv) {
  pfc::Stage stage("complete",
                   "Final correspondences Σ3: Σ2 plus the pairs of rejected feature points that are\n"
                   "symmetric nearest neighbours under Ψ of the vectors f_k = 1/(1 + g(x, c_k)/s)\n"
                   "over the pairs c_k of Σ2 (in Σ2's order) and respect tau with every pair of Σ2\n"
                   "and every pair added before (candidates by increasing Ψ); then the leave-one-out\n"
                   "verification drops the pairs the others contradict (listed under \"rejected\").\n"
                   "The same for each kernel pfc-kernel proposed (--select): Σ3 comes from Σ2 unless\n"
                   "a proposal ends with more than --select-margin times as many pairs, or Σ2's\n"
                   "result is unverified and a proposal's is verified with no fewer pairs. Unverified:\n"
                   "the verification stopped at --verify-min-pairs with pairs still contradicted;\n"
                   "the summary's \"verification_floor\" is then true (and a warning printed, unless -q).\n"
                   "Output: pfc.matches (stage sigma3).",
                   argc, argv);
  std::string input = "-", output = "-";
  pfc::CompletionParams params;
  double tau = -1;
  bool mixed = false;
  stage.add_input(input, "pfc.matches (sigma2, from pfc-kernel)");
  stage.add_output(output, "pfc.matches (sigma3)");
  stage.app().add_option("--tau", tau,
                         "REAL in (0, 1): stretching tolerance (default: the kernel's tau recorded in\n"
                         "the input, else " + std::to_string(params.tau) + ")")
      ->check(pfc::open_unit_interval());
  auto* mixed_opt = stage.app().add_flag(
      "--allow-mixed-types,!--no-allow-mixed-types", mixed,
      "let a minimum match a maximum (default: as recorded by pfc-assign in the input, else no)");
  stage.app().add_option("--rounds", params.rounds,
                         "INT >= 0: completion rounds after the paper's step (Hungarian on vectors w.r.t.\n"
                         "all pairs kept so far); 0 = the paper's step only")
      ->capture_default_str()->check(CLI::Range(0, 1000));
  double slack = -1;
  stage.app().add_option("--slack", slack,
                         "REAL >= 0, fraction of s: delta added to both distances of c (default: the\n"
                         "kernel's slack recorded in the input, else 0)")
      ->check(CLI::Range(0.0, 10.0));
  stage.app().add_option("--candidates", params.candidates,
                         "INT >= 0: in the further rounds, each point's this many least-Psi partners\n"
                         "(both ways) are candidates; 0 = the Hungarian assignment")
      ->capture_default_str()->check(CLI::Range(0, 1000));
  pfc::VerificationParams verify;
  stage.app().add_flag("--verify,!--no-verify", verify.enabled,
                       "then drop, one at a time, the pair most contradicted by the others (leave-one-out:\n"
                       "some point farther than --verify-exclusion fits its vectors w.r.t. the other pairs\n"
                       "better than its partner does; see common/matching/verification.h); default on")
      ->capture_default_str();
  stage.app().add_option("--verify-exclusion", verify.exclusion,
                         "REAL >= 0, fraction of s: alternatives this near the pair's point don't contradict it")
      ->capture_default_str()->check(CLI::Range(0.0, 10.0));
  stage.app().add_option("--verify-ratio", verify.ratio,
                         "REAL > 0: a pair is contradicted when its Psi exceeds this times the best alternative's")
      ->capture_default_str()->check(CLI::Range(1e-6, 1e6));
  stage.app().add_option("--verify-min-pairs", verify.min_pairs,
                         "INT >= 2: the verification never leaves fewer pairs than this")
      ->capture_default_str()->check(CLI::Range(2, 1000000));
  bool select = true;
  stage.app().add_flag("--select,!--no-select", select,
                       "complete and verify every kernel the kernel stage proposed (\"proposals\" in\n"
                       "the input) besides Σ2, and keep the one that ends with the most pairs (Σ2\n"
                       "first, see --select-margin)")
      ->capture_default_str();
  int threads = 0;
  stage.app().add_option("--threads", threads,
                         "INT >= 0: threads for the kernels tried, 0 = all cores (does not change the output)")
      ->capture_default_str()->check(CLI::Range(0, 1024));
  double select_margin = 1.25;
  stage.app().add_option("--select-margin", select_margin,
                         "REAL >= 1: a later kernel replaces the one chosen so far only when it ends with\n"
                         "more than this times as many pairs")
      ->capture_default_str()->check(CLI::Range(1.0, 1000.0));
  std::string scale_mode = "own";
  stage.app().add_option("--scale", scale_mode,
                         "the s of f = 1/(1 + g/s) in the completion and verification: own = each side\n"
                         "its own sqrt(area) | common = the mean of the two (the kernel's tau test\n"
                         "compares raw geodesic lengths too; a partial surface's own s is smaller) |\n"
                         "auto = own, and common when the result chosen with own is unverified\n"
                         "(\"scale\" in the summary says which was used)")
      ->capture_default_str()->check(CLI::IsMember({"auto", "common", "own"}));
  pfc::OrientationParams orient;
  pfc::add_orientation_options(stage.app(), orient);
  pfc::ObserverParams observers;
  // The completion's lenient level is looser than the kernel's (1.0 rad): the
  // verification after it catches the near misses and wrong clusters a loose
  // check lets through, and a strict check refuses right pairs while the
  // observers are located by a few kernel pairs only (cat0-cat9: 8 -> 17 pairs).
  observers.max_residual = 1.5;
  pfc::add_observer_options(stage.app(), observers);
  return stage.run([&] {
    pfc::Matches m = pfc::read_matches(input, "sigma2");
    const pfc::json& h = m.history;
    if (tau >= 0) {
      params.tau = tau;
    } else if (h.contains("kernel") && h["kernel"].contains("tau") && h["kernel"]["tau"].is_number()) {
      params.tau = h["kernel"]["tau"].get<double>();
    }
    if (slack >= 0) {
      params.slack = slack;
    } else if (h.contains("kernel") && h["kernel"].contains("slack") && h["kernel"]["slack"].is_number()) {
      params.slack = h["kernel"]["slack"].get<double>();
    }
    if (mixed_opt->count() > 0) {
      params.allow_mixed_types = mixed;
    } else if (h.contains("assign") && h["assign"].contains("allow_mixed_types") &&
               h["assign"]["allow_mixed_types"].is_boolean()) {
      params.allow_mixed_types = h["assign"]["allow_mixed_types"].get<bool>();
    }
    if (!(params.tau > 0 && params.tau < 1)) throw pfc::Error("tau must lie in (0, 1)");
    verify.allow_mixed_types = params.allow_mixed_types;
    pfc::SelectionParams sp;
    sp.select = select;
    sp.margin = select_margin;
    sp.scale = pfc::parse_scale_mode(scale_mode);
    sp.threads = threads;
    pfc::SelectionResult sel = pfc::complete_and_select(m, params, orient, observers, verify, sp);
    const pfc::KernelOutcome& best = sel.best;
    const int chosen = sel.chosen;
    const size_t n_sigma2 = m.pairs.size();
    m.pairs = best.pairs;
    m.proposals.clear();
    pfc::json pj{{"tau", params.tau},
                       {"allow_mixed_types", params.allow_mixed_types},
                       {"vector", "f_k = 1/(1 + g(x, c_k)/s), k over sigma2 in order"},
                       {"dissimilarity", "mean_absolute_difference"},
                       {"rounds", params.rounds},
                       {"candidates", params.candidates},
                       {"slack", params.slack}};
    pj["select"] = select;
    pj["select_margin"] = select_margin;
    pj["verify"] = verify.enabled;
    pj["verify_exclusion"] = verify.exclusion;
    pj["verify_ratio"] = verify.ratio;
    pj["verify_min_pairs"] = verify.min_pairs;
    pj["scale"] = scale_mode;
    pfc::add_orientation_params(pj, orient);
    pfc::add_observer_params(pj, observers);
    m.stage = "sigma3";
    m.rejected = best.dropped;
    m.history["complete"] = pj;
    m.summary = pfc::json{{"n_sigma2", n_sigma2},
                          {"kernel_chosen", chosen},
                          {"n_kernel", best.n_kernel},
                          {"n_added", best.n_added},
                          {"n_completed", best.n_completed},
                          {"n_removed_by_verification", best.dropped.size()},
                          {"n_pairs", m.pairs.size()},
                          {"kernels_tried", sel.sizes.size()},
                          {"verification_floor", best.unverified},
                          {"scale", pfc::to_string(sel.scale_used)},
                          {"verified_sizes", sel.sizes}};
    pfc::write_matches(output, m, stage.producer(pj));
    stage.log("kernel " + std::to_string(chosen) + " of " + std::to_string(sel.sizes.size()) + ": " +
              std::to_string(best.n_kernel) + " + " + std::to_string(best.n_added) + " - " +
              std::to_string(best.dropped.size()) + " (verification) pairs at tau = " +
              std::to_string(params.tau));
    if (best.unverified)
      stage.log("warning: the verification stopped at its floor of " + std::to_string(verify.min_pairs) +
                " pairs with pairs still contradicted; every kernel tried ended so: the result is not "
                "verified");
  });
}
