// pfc-complete: the final correspondences Σ3 = Σ2 plus symmetric nearest
// neighbours among the rejected feature points, by feature vectors with
// respect to the matched points of Σ2 (see common/completion.h).
// Then the leave-one-out verification (common/verification.h) drops the pairs
// the others contradict; they are listed under "rejected".
// Output: pfc.matches with stage "sigma3"; added pairs have origin "completion".
#include "completion.h"
#include "verification.h"
#include "matches.h"
#include "orientation_options.h"
#include "stage.h"

#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  pfc::Stage stage("complete",
                   "Final correspondences Σ3: Σ2 plus the pairs of rejected feature points that are\n"
                   "symmetric nearest neighbours under Ψ of the vectors f_k = 1/(1 + g(x, c_k)/s)\n"
                   "over the pairs c_k of Σ2 (in Σ2's order) and respect tau with every pair of Σ2\n"
                   "and every pair added before (candidates by increasing Ψ); then the leave-one-out\n"
                   "verification drops the pairs the others contradict (listed under \"rejected\").\n"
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
                       "better than its partner does; see common/verification.h); default on")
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
  pfc::OrientationParams orient;
  pfc::add_orientation_options(stage.app(), orient);
  pfc::ObserverParams observers;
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
    std::vector<pfc::FeaturePair> sigma2;
    for (const pfc::MatchPair& p : m.pairs) sigma2.push_back(p.pair);
    const std::vector<pfc::CompletionPair> added =
        pfc::complete_correspondences(sigma2, m.a, m.b, params, orient, observers);
    for (const pfc::CompletionPair& c : added) {
      pfc::MatchPair p;
      p.pair = c.pair;
      p.cost = c.cost;
      p.origin = pfc::PairOrigin::Completion;
      m.pairs.push_back(p);
    }
    verify.allow_mixed_types = params.allow_mixed_types;
    std::vector<pfc::FeaturePair> all;
    for (const pfc::MatchPair& p : m.pairs) all.push_back(p.pair);
    std::vector<pfc::FeatureType> types_a, types_b;
    for (const pfc::Feature& x : m.a.features) types_a.push_back(x.type);
    for (const pfc::Feature& x : m.b.features) types_b.push_back(x.type);
    const pfc::VerificationResult checked = pfc::verify_correspondences(
        all, m.a.geodesics, m.b.geodesics, types_a, types_b, m.a.scale, m.b.scale, verify);
    std::vector<pfc::MatchPair> kept_pairs, dropped;
    for (int i : checked.kept) kept_pairs.push_back(m.pairs[i]);
    for (int i : checked.removed) dropped.push_back(m.pairs[i]);
    const size_t n_completed = m.pairs.size();
    m.pairs = kept_pairs;
    pfc::json pj{{"tau", params.tau},
                       {"allow_mixed_types", params.allow_mixed_types},
                       {"vector", "f_k = 1/(1 + g(x, c_k)/s), k over sigma2 in order"},
                       {"dissimilarity", "mean_absolute_difference"},
                       {"rounds", params.rounds},
                       {"candidates", params.candidates},
                       {"slack", params.slack}};
    pj["verify"] = verify.enabled;
    pj["verify_exclusion"] = verify.exclusion;
    pj["verify_ratio"] = verify.ratio;
    pj["verify_min_pairs"] = verify.min_pairs;
    pfc::add_orientation_params(pj, orient);
    pfc::add_observer_params(pj, observers);
    m.stage = "sigma3";
    m.rejected = dropped;
    m.history["complete"] = pj;
    m.summary = pfc::json{{"n_sigma2", sigma2.size()},
                          {"n_added", added.size()},
                          {"n_completed", n_completed},
                          {"n_removed_by_verification", dropped.size()},
                          {"n_pairs", m.pairs.size()}};
    pfc::write_matches(output, m, stage.producer(pj));
    stage.log(std::to_string(sigma2.size()) + " + " + std::to_string(added.size()) + " - " +
              std::to_string(dropped.size()) + " (verification) pairs at tau = " +
              std::to_string(params.tau));
  });
}
