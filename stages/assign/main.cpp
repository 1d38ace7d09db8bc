// pfc-assign: the initial correspondences Σ1 between the feature points of
// two meshes: Ψ (mean absolute difference of the sorted feature vectors) of
// every feature of S against every feature of S̃, then the minimum-cost
// assignment (Hungarian algorithm). Output: pfc.matches with stage "sigma1".
#include "hungarian.h"
#include "matches.h"
#include "stage.h"

int main(int argc, char** argv) {
  pfc::Stage stage("assign",
                   "Initial feature correspondences Σ1: Ψ = mean |f_j(x) - f_j(x~)| over the R\n"
                   "entries of the sorted feature vectors, minimized over one-to-one assignments\n"
                   "(Hungarian algorithm; rectangular: every feature of the smaller side is\n"
                   "assigned). Output: pfc.matches (stage sigma1), embedding both feature lists,\n"
                   "scales and feature geodesics so later stages need no other input.",
                   argc, argv);
  std::string input_a = "-", input_b, output = "-";
  pfc::AssignParams params;
  stage.add_input(input_a, "pfc.descriptors of S (mesh a, from pfc-features)");
  stage.app().add_option("input_b", input_b, "pfc.descriptors of S~ (mesh b); '-' = stdin")
      ->required()->type_name("FILE");
  stage.add_output(output, "pfc.matches (sigma1)");
  stage.app().add_flag("--allow-mixed-types", params.allow_mixed_types,
                       "let a minimum match a maximum (default: types must agree)");
  stage.app().add_option("--alternatives", params.alternatives,
                         "INT >= 0: also list each feature's this many lowest-dissimilarity partners\n"
                         "(both ways) for pfc-kernel to choose from; 0 = the assignment only")
      ->capture_default_str()->check(CLI::Range(0, 1000));
  return stage.run([&] {
    if (input_a == "-" && input_b == "-") throw pfc::Error("only one input can be stdin");
    const pfc::Descriptors a = pfc::read_descriptors(input_a);
    const pfc::Descriptors b = pfc::read_descriptors(input_b);
    const pfc::json pj{{"allow_mixed_types", params.allow_mixed_types},
                       {"dissimilarity", "mean_absolute_difference"},
                       {"alternatives", params.alternatives}};
    pfc::Matches m;
    m.stage = "sigma1";
    m.a = a.side;
    m.b = b.side;
    m.pairs = pfc::assign_features(a, b, params);
    m.alternatives = pfc::alternative_pairs(a, b, m.pairs, params);
    m.history = pfc::json{{"assign", pj}};
    double total = 0;
    for (const pfc::MatchPair& p : m.pairs) total += p.cost;
    m.summary = pfc::json{{"n_features_a", a.side.features.size()},
                          {"n_features_b", b.side.features.size()},
                          {"n_pairs", m.pairs.size()},
                          {"total_cost", total}};
    pfc::write_matches(output, m, stage.producer(pj));
    stage.log(std::to_string(m.pairs.size()) + " pairs from " +
              std::to_string(a.side.features.size()) + " x " +
              std::to_string(b.side.features.size()) + " features, total Ψ " +
              std::to_string(total));
  });
}
