// pfc-assign: the initial correspondences Σ1 between the feature points of
// two meshes: the dissimilarity Ψ of every feature of S against every feature
// of S̃ (by default of their geodesic area functions, or the paper's mean
// absolute difference of the sorted feature vectors), then the minimum-cost
// assignment (Hungarian algorithm). Output: pfc.matches with stage "sigma1".
#include "matching/assign.h"
#include "io/matches.h"
#include "core/stage.h"

int main(int argc, char** argv) {
  pfc::Stage stage("assign",
                   "Initial feature correspondences Σ1: the dissimilarity Ψ of two feature points,\n"
                   "minimized over one-to-one assignments (Hungarian algorithm; rectangular: every\n"
                   "feature of the smaller side is assigned). Ψ (--dissimilarity): area (default) =\n"
                   "mean over r = r0 k / steps of |A(r) - A~(r)| / (pi r0^2), A(r) = s^2 / R times\n"
                   "the samples within geodesic distance r (the surface area within r, in mesh\n"
                   "units, so a part of a surface keeps it away from its cut); vectors = the\n"
                   "paper's mean |f_j(x) - f_j(x~)| over the R entries of the sorted vectors.\n"
                   "Output: pfc.matches (stage sigma1), embedding both feature lists, scales and\n"
                   "feature geodesics so later stages need no other input.",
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
  std::string dissimilarity = pfc::to_string(params.dissimilarity);
  stage.app().add_option("--dissimilarity", dissimilarity,
                         "Ψ of a pair: vectors (the paper's, over the whole sorted vectors) | area (the\n"
                         "geodesic area functions up to --area-radius, in mesh units: a part of a\n"
                         "surface keeps them away from its cut)")
      ->capture_default_str()->check(CLI::IsMember(pfc::dissimilarity_names()));
  stage.app().add_option("--area-radius", params.area_radius,
                         "REAL > 0, fraction of the larger s: radius r0 of the area functions")
      ->capture_default_str()->check(CLI::Range(1e-6, 10.0));
  stage.app().add_option("--area-steps", params.area_steps, "INT >= 1: radii compared, r0 k / steps")
      ->capture_default_str()->check(CLI::Range(1, 100000));
  return stage.run([&] {
    params.dissimilarity = pfc::parse_dissimilarity(dissimilarity);
    if (input_a == "-" && input_b == "-") throw pfc::Error("only one input can be stdin");
    const pfc::Descriptors a = pfc::read_descriptors(input_a);
    const pfc::Descriptors b = pfc::read_descriptors(input_b);
    const pfc::Matches m = pfc::run_assign(a, b, params);
    pfc::write_matches(output, m, stage.producer(pfc::to_json(params)));
    stage.log(std::to_string(m.pairs.size()) + " pairs from " + std::to_string(m.a.features.size()) + " x " +
              std::to_string(m.b.features.size()) + " features, total Ψ " +
              std::to_string(m.summary["total_cost"].get<double>()));
    for (const pfc::json& w : m.warnings) stage.log("warning: " + w["message"].get<std::string>());
  });
}
