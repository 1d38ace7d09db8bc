// pfc-persistence: persistence pairs of the extrema of the field in a
// pfc.critical file, and the feature points (extrema of relative persistence
// above kappa), written as pfc.persistence JSON.
#include "io/envelope.h"
#include "io/mesh_io.h"
#include "topology/persistence.h"
#include "core/stage.h"

int main(int argc, char** argv) {
  pfc::Stage stage(
      "persistence",
      "Persistence of the minima (sublevel sets) and maxima (superlevel sets; boundary edges\n"
      "join an 'outside' node) of the field in a pfc.critical file, by union-find on its Morse\n"
      "complex, and the feature points: extrema whose persistence RELATIVE TO THE SCALE is\n"
      "above kappa. scale = quantile(high) - quantile(low) of the field values over all\n"
      "vertices (default 99th minus 1st percentile; max - min if that is 0). The global\n"
      "min/max of a component (essential) has persistence (component max - component min).\n"
      "Output (pfc.persistence JSON): all pairs, and \"features\" sorted by decreasing\n"
      "relative persistence, then vertex id.",
      argc, argv);
  std::string input = "-", output = "-", mesh_path;
  pfc::PersistenceParams params;
  stage.add_input(input, "pfc.critical JSON (from pfc-critical)");
  stage.add_output(output, "pfc.persistence JSON");
  auto& app = stage.app();
  app.add_option("--kappa", params.kappa,
                 "REAL >= 0: keep extrema with persistence / scale > kappa (dimensionless)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--scale-low-quantile", params.scale_low_quantile,
                 "REAL in [0, 1]: lower quantile of the field values defining the scale")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  app.add_option("--scale-high-quantile", params.scale_high_quantile,
                 "REAL in [0, 1]: upper quantile of the field values defining the scale")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  app.add_option("--min-separation", params.min_separation,
                 "REAL >= 0, mesh units: drop a feature closer (Euclidean) than this to a more\n"
                 "persistent feature of the same type; 0 = off")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--mesh", mesh_path,
                 "PATH: optional mesh (e.g. the curvature PLY) to check the input's fingerprint against");
  return stage.run([&] {
    if (params.scale_low_quantile > params.scale_high_quantile)
      throw pfc::Error("--scale-low-quantile must not exceed --scale-high-quantile");
    const pfc::json doc = pfc::read_document(input, "pfc.critical", 1);
    if (!mesh_path.empty()) pfc::check_mesh(doc, pfc::mesh_info(pfc::read_mesh(mesh_path)), input);
    const pfc::CriticalDocument crit = pfc::critical_from_json(doc, input);
    const pfc::PersistenceResult pers = pfc::compute_persistence(crit.morse);
    const double scale = pfc::field_scale(crit.field, params);
    const std::vector<pfc::PersistentFeature> features =
        pfc::select_features(pers, scale, params, crit.positions);
    stage.log(std::to_string(features.size()) + " features (kappa " + std::to_string(params.kappa) +
              " of scale " + std::to_string(scale) + ") from " + std::to_string(pers.pairs.size()) +
              " pairs");
    pfc::json out = pfc::make_envelope("pfc.persistence", 1, stage.producer(pfc::to_json(params)),
                                       nullptr);
    out["mesh"] = pfc::require(doc, "mesh", input);
    pfc::add_persistence_payload(out, pers, features, scale, params, crit.field_name);
    pfc::write_document(output, out);
  });
}
