// pfc-persistence: persistence pairs of the extrema of the field in a
// pfc.critical file, and the feature points (extrema of relative persistence
// above kappa), written as pfc.persistence JSON.
#include "core/stage.h"
#include "io/critical.h"
#include "io/persistence.h"
#include "topology/persistence.h"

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
    const pfc::CriticalFile crit = pfc::read_critical(input, mesh_path);
    const pfc::PersistenceRun r = pfc::run_persistence(crit.content, params);
    stage.log(std::to_string(r.features.size()) + " features (kappa " + std::to_string(params.kappa) +
              " of scale " + std::to_string(r.scale) + ") from " + std::to_string(r.persistence.pairs.size()) +
              " pairs");
    pfc::write_persistence(output, r, params, crit.content.field_name, crit.mesh, stage.producer(params),
                           crit.components);
  });
}
