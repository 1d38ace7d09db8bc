// pfc-critical: critical cells of a per-vertex field (discrete Morse theory,
// ProcessLowerStars of Robins, Wood & Sheppard 2011), written as pfc.critical JSON.
#include "io/mesh_io.h"
#include "topology/critical.h"
#include "core/stage.h"

int main(int argc, char** argv) {
  pfc::Stage stage("critical",
                   "Critical cells of a per-vertex field by discrete Morse theory (ProcessLowerStars,\n"
                   "Robins, Wood & Sheppard 2011) on the triangle mesh as a simplicial complex.\n"
                   "Vertices are ordered by (value, vertex id); a cell's key is its vertices' keys\n"
                   "sorted descending, compared lexicographically. Output (pfc.critical JSON): the\n"
                   "minima (vertices), saddles (edges) and maxima (triangles) with their highest\n"
                   "vertex and value, each saddle's gradient paths to minima and maxima, the\n"
                   "components' extents and the field values (what pfc-persistence needs).",
                   argc, argv);
  std::string input = "-", output = "-", field_name = "gauss_curv";
  stage.add_input(input, "curvature PLY (from pfc-curvature)");
  stage.add_output(output, "pfc.critical JSON");
  stage.app()
      .add_option("--field", field_name, "NAME: the PLY vertex property to analyse")
      ->capture_default_str();
  return stage.run([&] {
    const pfc::MeshFile file = pfc::read_mesh_file(input);
    const std::vector<double>& field = pfc::require_field(file, field_name, input);
    const pfc::CellComplex complex = pfc::build_complex(file.mesh);
    const pfc::MorseResult morse = pfc::process_lower_stars(complex, field);
    stage.log(std::to_string(morse.n_minima) + " minima, " + std::to_string(morse.n_saddles) +
              " saddles, " + std::to_string(morse.n_maxima) + " maxima (Euler characteristic " +
              std::to_string(complex.euler_characteristic()) + ")");
    const pfc::MeshInfo info = pfc::mesh_info(file.mesh);
    pfc::json doc = pfc::make_envelope("pfc.critical", 1,
                                       stage.producer(pfc::json{{"field", field_name}}), &info);
    pfc::add_critical_payload(doc, complex, morse, field, field_name, file.mesh);
    pfc::write_document(output, doc);
  });
}
