// pfc-critical: critical cells of a per-vertex field (discrete Morse theory,
// ProcessLowerStars of Robins, Wood & Sheppard 2011), written as pfc.critical JSON.
#include "core/stage.h"
#include "io/critical.h"
#include "io/mesh_io.h"
#include "topology/critical.h"

int main(int argc, char** argv) {
  pfc::Stage stage("critical",
                   "Critical cells of a per-vertex field by discrete Morse theory (ProcessLowerStars,\n"
                   "Robins, Wood & Sheppard 2011) on the triangle mesh as a simplicial complex.\n"
                   "Vertices are ordered by (value, vertex id); a cell's key is its vertices' keys\n"
                   "sorted descending, compared lexicographically. Output (pfc.critical JSON): the\n"
                   "minima (vertices), saddles (edges) and maxima (triangles) with their highest\n"
                   "vertex and value, each saddle's gradient paths to minima and maxima, the\n"
                   "components' extents and the field values (what pfc-persistence needs).\n"
                   "A mesh of several components (a scan with islands, vertices without faces):\n"
                   "only the critical cells of its largest component by area are written, and\n"
                   "\"mesh_components\" records what was kept.",
                   argc, argv);
  std::string input = "-", output = "-";
  pfc::CriticalParams params;
  stage.add_input(input, "curvature PLY (from pfc-curvature)");
  stage.add_output(output, "pfc.critical JSON");
  stage.app()
      .add_option("--field", params.field, "NAME: the PLY vertex property to analyse")
      ->capture_default_str();
  return stage.run([&] {
    const pfc::MeshFile file = pfc::read_mesh_file(input);
    const std::vector<double>& field = pfc::require_field(file, params.field, input);
    const pfc::CriticalResult r = pfc::run_critical(file.mesh, field);
    if (r.components.restricts())
      stage.log("warning: " + pfc::component_summary_line(r.components) + "; " + std::to_string(r.n_ignored_cells) +
                " critical cells there left out");
    stage.log(std::to_string(r.morse.n_minima) + " minima, " + std::to_string(r.morse.n_saddles) +
              " saddles, " + std::to_string(r.morse.n_maxima) + " maxima (Euler characteristic " +
              std::to_string(r.complex.euler_characteristic()) + ")");
    pfc::write_critical(output, r, field, params, file.mesh, stage.producer(params));
  });
}
