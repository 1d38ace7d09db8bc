// pfc-complete: the final correspondences Σ3 = Σ2 completed, verified and chosen
// among the kernels proposed (common/matching/complete.h, selection.h, verification.h).
// Output: pfc.matches with stage "sigma3"; added pairs have origin "completion".
#include <string>

#include "core/stage.h"
#include "io/matches.h"
#include "matching/complete.h"
#include "matching/complete_options.h"
#include "matching/orientation_options.h"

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
                   "the summary's \"verification_floor\" is then true, and the result carries the\n"
                   "untrusted warning sigma3_unverified (printed even with -q).\n"
                   "Each verified result is judged as a whole, direct or mirrored (--resolve-orientation):\n"
                   "the pairs of the minority orientation are dropped before the choice; the summary's\n"
                   "\"orientation\" records the orientation kept, the evidence and the pairs dropped.\n"
                   "Output: pfc.matches (stage sigma3).",
                   argc, argv);
  std::string input = "-", output = "-";
  pfc::CompleteStageParams params;
  pfc::CompletionParams& c = params.completion;
  double tau = -1, slack = -1, extend_slack = -1;
  bool mixed = false;
  stage.add_input(input, "pfc.matches (sigma2, from pfc-kernel)");
  stage.add_output(output, "pfc.matches (sigma3)");
  auto* tau_opt = stage.app().add_option("--tau", tau,
                         "REAL in (0, 1): stretching tolerance (default: the kernel's tau recorded in\n"
                         "the input, else " + std::to_string(c.tau) + ")")
      ->check(pfc::open_unit_interval());
  auto* mixed_opt = stage.app().add_flag(
      "--allow-mixed-types,!--no-allow-mixed-types", mixed,
      "let a minimum match a maximum (default: as recorded by pfc-assign in the input, else no)");
  stage.app().add_option("--rounds", c.rounds,
                         "INT >= 0: completion rounds after the paper's step (Hungarian on vectors w.r.t.\n"
                         "all pairs kept so far); 0 = the paper's step only")
      ->capture_default_str()->check(CLI::Range(0, 1000));
  auto* slack_opt = stage.app().add_option("--slack", slack,
                         "REAL >= 0, fraction of s: delta added to both distances of c (default: the\n"
                         "kernel's slack recorded in the input, else 0)")
      ->check(CLI::Range(0.0, 10.0));
  auto* extend_slack_opt = stage.app().add_option("--extend-slack", extend_slack,
                         "REAL >= 0, fraction of s: delta added to both distances of c in the extension\n"
                         "(--extend; default: the kernel's separation recorded in the input, else 0.03)")
      ->check(CLI::Range(0.0, 10.0));
  stage.app().add_option("--candidates", c.candidates,
                         "INT >= 0: in the further rounds, each point's this many least-Psi partners\n"
                         "(both ways) are candidates; 0 = the Hungarian assignment")
      ->capture_default_str()->check(CLI::Range(0, 1000));
  pfc::add_verification_options(stage.app(), params.verification);
  pfc::add_selection_options(stage.app(), params.selection);
  pfc::add_orientation_options(stage.app(), params.orientation);
  pfc::add_observer_options(stage.app(), params.observers);  // lenient level 1.5 (matching/complete.h)
  return stage.run([&] {
    if (tau_opt->count() > 0) params.tau = tau;
    if (slack_opt->count() > 0) params.slack = slack;
    if (extend_slack_opt->count() > 0) params.extend_slack = extend_slack;
    if (mixed_opt->count() > 0) params.allow_mixed_types = mixed;
    const pfc::Matches m = pfc::run_complete(pfc::read_matches(input, "sigma2"), params);
    const pfc::json& pj = m.history.at("complete");
    pfc::write_matches(output, m, stage.producer(pj));
    const pfc::json& s = m.summary;
    stage.log("kernel " + std::to_string(s["kernel_chosen"].get<int>()) + " of " +
              std::to_string(s["kernels_tried"].get<size_t>()) + ": " + std::to_string(s["n_kernel"].get<size_t>()) +
              " + " + std::to_string(s["n_added"].get<size_t>()) + " - " +
              std::to_string(s["n_removed_by_verification"].get<size_t>()) + " (verification) pairs at tau = " +
              std::to_string(pj["tau"].get<double>()));
    if (s.contains("orientation")) {
      const pfc::json& o = s["orientation"];
      std::string line = "orientation: " + o["kept"].get<std::string>() + ", margin " +
                         std::to_string(o["margin"].get<double>());
      if (o["mixed"].get<bool>())
        line += "; the result mixed orientations: " + std::to_string(o["dropped"].size()) +
                " pair(s) inconsistent with it dropped";
      stage.log(line);
    }
    // The warnings pfc-assign made (messy meshes) and, when the result is
    // not verified, run_complete's (sigma3_unverified).
    for (const pfc::json& w : m.warnings) stage.warn(w);
  });
}
