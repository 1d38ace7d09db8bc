// pfc-degrade: a degraded copy of a mesh (noise, outliers, holes, partial
// model, topological noise; paper section 4.1) and the vertex map from its
// vertices to the input's, for scoring against the ground truth.
#include <memory>

#include "core/stage.h"
#include "io/mesh_io.h"
#include "io/vertex_map.h"
#include "synthetic/degrade.h"

int main(int argc, char** argv) {
  pfc::Stage stage(
      "degrade",
      "Degrade a mesh, seeded (same seed, same bytes), and write the vertex map.\n"
      "Types and levels L = 1 | 2 | 3:\n"
      "  noise     every coordinate += N(0, sigma^2), sigma = L x --noise-sigma x mean edge length\n"
      "            (not the paper's 20 / 40 / 60 % of the bounding-ball radius, which erases the shape)\n"
      "  outliers  each vertex, with probability --outlier-probability, moves along its unit\n"
      "            area-weighted outer normal by L x --outlier-offset x bounding-box diagonal\n"
      "  holes     L1: removes the faces around --hole-count centres (Euclidean farthest points\n"
      "            from a seeded random vertex); L2 / L3: then removes every face with a vertex on\n"
      "            the boundary once / twice more; unused vertices dropped, the rest renumbered\n"
      "  partial   removes the vertices beyond the plane --axis = c that cuts off 17 / 33 / 50 %\n"
      "            of the bounding-box extent along --axis (of --reference if given, else of the\n"
      "            input), on the --side side, and the faces using them; renumbered\n"
      "  topology  L x --handles-per-level handles: each removes one triangle at two vertices\n"
      "            close in space whose edge-graph distance exceeds --handle-min-distance x\n"
      "            bounding-box diagonal, and joins the two holes by a straight triangle tube\n"
      "            (Euler characteristic -2 per handle; original vertices unchanged, tube\n"
      "            vertices appended with map -1)\n"
      "Faces touching a vertex that would be non-manifold are removed too. Output mesh format\n"
      "by extension of -o (.off .obj .ply .stl; '-' = OFF on stdout). Map (--map): text, line i\n"
      "= 0-based vertex id of the input for vertex i of the output, -1 = none (pfc-evaluate --truth).",
      argc, argv);
  std::string input = "-", output = "-", map_path, reference_path, type, axis = "x", side = "high";
  pfc::DegradeParams params;
  stage.add_input(input, "mesh (OFF, OBJ, PLY, STL)");
  stage.add_output(output, "degraded mesh, format by extension");
  CLI::App& app = stage.app();
  app.add_option("--map", map_path, "FILE: vertex map output ('-' = stdout if -o is a file)")->type_name("FILE");
  app.add_option("-t,--type", type, "degradation: noise | outliers | holes | partial | topology")
      ->required()->check(CLI::IsMember(pfc::degrade_type_names()));
  app.add_option("-l,--level", params.level, "INT in {1, 2, 3}: strength")
      ->capture_default_str()->check(CLI::Range(1, 3));
  app.add_option("-s,--seed", params.seed, "UINT: random seed")->capture_default_str();
  app.add_option("--noise-sigma", params.noise_sigma,
                 "REAL >= 0: noise sigma per level, fraction of the mean edge length")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--outlier-probability", params.outlier_probability,
                 "REAL in [0, 1]: probability that a vertex becomes an outlier")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  app.add_option("--outlier-offset", params.outlier_offset,
                 "REAL >= 0: outlier offset per level, fraction of the bounding-box diagonal")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--hole-count", params.hole_count, "INT >= 1: number of hole centres")
      ->capture_default_str()->check(CLI::Range(1, 1000000));
  app.add_option("--reference", reference_path,
                 "FILE: partial only: mesh with the same vertex ids (e.g. the null pose) on which\n"
                 "the cut is decided; default: the input")->type_name("FILE");
  app.add_option("--axis", axis, "partial: normal of the cut plane, x | y | z (TOSCA symmetry plane: x = 0)")
      ->capture_default_str()->check(CLI::IsMember({"x", "y", "z"}));
  app.add_option("--side", side, "partial: side removed, high (coordinate > c) | low (< c)")
      ->capture_default_str()->check(CLI::IsMember({"high", "low"}));
  app.add_option("--handles-per-level", params.handles_per_level, "INT >= 1: topology: handles per level")
      ->capture_default_str()->check(CLI::Range(1, 1000));
  app.add_option("--handle-min-distance", params.handle_min_graph_distance,
                 "REAL > 0: topology: minimum edge-graph distance between the two ends of a handle,\n"
                 "fraction of the bounding-box diagonal")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--handle-separation", params.handle_separation,
                 "REAL >= 0: topology: minimum distance between ends of different handles,\n"
                 "fraction of the bounding-box diagonal")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.callback([&] {
    if (map_path == "-" && output == "-") throw CLI::ValidationError("--map", "mesh and map cannot both go to stdout");
    if (!reference_path.empty() && type != "partial")
      throw CLI::ValidationError("--reference", "only used with --type partial");
  });
  return stage.run([&] {
    params.type = pfc::parse_degrade_type(type);
    params.partial_axis = axis == "x" ? 0 : axis == "y" ? 1 : 2;
    params.partial_remove_high = side == "high";
    const pfc::Mesh mesh = pfc::read_mesh(input);
    std::unique_ptr<pfc::Mesh> reference;
    if (!reference_path.empty()) reference = std::make_unique<pfc::Mesh>(pfc::read_mesh(reference_path));
    const pfc::Degraded out = pfc::run_degrade(mesh, params, reference.get());
    stage.log(type + " level " + std::to_string(params.level) + ": " + pfc::degrade_summary(mesh, out.mesh));
    pfc::write_mesh(output, out.mesh);
    if (!map_path.empty()) pfc::write_vertex_map(map_path, out.vertex_map);
  });
}
