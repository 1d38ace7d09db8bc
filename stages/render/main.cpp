// pfc-render: PNG pictures (headless CPU rasterizer) of a mesh coloured by a
// vertex field, a mesh with marked points, or two meshes side by side with
// their correspondences; optionally the same scene as PLY for MeshLab.
#include "core/stage.h"
#include "io/map.h"
#include "io/matches.h"
#include "io/mesh_io.h"
#include "render/render.h"

int main(int argc, char** argv) {
  pfc::Stage stage("render",
                   "Pictures (PNG, software rasterizer, no display needed) of\n"
                   "  field:   a mesh coloured by a vertex field (diverging blue-white-red, colour bar),\n"
                   "  points:  a mesh with critical points or features (minima blue squares, maxima\n"
                   "           red discs, saddles green diamonds; hidden ones dimmed),\n"
                   "  matches: two meshes side by side with correspondences (same colour per pair,\n"
                   "           joined by a line; lines green/orange/red by class with --evaluation),\n"
                   "  transfer: a dense map (pfc.map): mesh a in a pattern of its own (colour = position\n"
                   "           in its bounding box, checker cubes darkened), mesh b coloured through\n"
                   "           the map; flips show as swapped colours, tears as broken squares.",
                   argc, argv);
  CLI::App& app = stage.app();
  app.require_subcommand(1);

  pfc::RenderOptions fo, po, mo;  // field, points, matches
  std::string f_input = "-", f_field = "gauss_curv", f_range;
  double f_percentile = 98;
  CLI::App* field = app.add_subcommand("field", "a mesh coloured by a per-vertex field");
  field->add_option("input", f_input, "mesh with fields (PLY from pfc-curvature); '-' = stdin")
      ->capture_default_str()->type_name("FILE");
  field->add_option("--field", f_field, "vertex property to show (gauss_curv, mean_curv, quality, ...)")
      ->capture_default_str()->type_name("NAME");
  field->add_option("--percentile", f_percentile,
                    "REAL in [0, 100]: range = +-(this percentile of |field|)")
      ->capture_default_str()->check(CLI::Range(0.0, 100.0));
  field->add_option("--range", f_range, "LO,HI: explicit range (field units) instead")->type_name("LO,HI");
  pfc::add_render_options(*field, fo, "800x800");

  std::string p_input = "-", p_points, p_field;
  bool p_saddles = false;
  CLI::App* points = app.add_subcommand("points", "a mesh with critical points or features marked");
  points->add_option("input", p_input, "mesh (OFF, OBJ, PLY, STL); '-' = stdin")
      ->capture_default_str()->type_name("FILE");
  points->add_option("--points", p_points, "pfc.critical (pfc-critical) or pfc.persistence (features)")
      ->required()->type_name("FILE");
  points->add_option("--field", p_field, "colour the mesh by this vertex field (default: grey)")
      ->type_name("NAME");
  points->add_flag("--saddles", p_saddles, "also mark saddles (pfc.critical)");
  pfc::add_render_options(*points, po, "800x800");

  std::string m_input = "-", m_mesh_a, m_mesh_b, m_eval;
  CLI::App* matches = app.add_subcommand("matches", "two meshes side by side with correspondences");
  matches->add_option("input", m_input, "pfc.matches (sigma1, sigma2 or sigma3); '-' = stdin")
      ->capture_default_str()->type_name("FILE");
  matches->add_option("--mesh-a", m_mesh_a, "mesh a (S) of the matches")->required()->type_name("FILE");
  matches->add_option("--mesh-b", m_mesh_b, "mesh b (S~)")->required()->type_name("FILE");
  matches->add_option("--evaluation", m_eval, "pfc.evaluation: colour lines by class")->type_name("FILE");
  pfc::add_render_options(*matches, mo, "1600x800");

  std::string t_input = "-", t_mesh_a, t_mesh_b;
  int t_cells = 8;
  pfc::RenderOptions to;  // transfer
  CLI::App* transfer = app.add_subcommand("transfer", "a dense map: a pattern on mesh a carried to mesh b");
  transfer->add_option("input", t_input, "pfc.map (pfc-dense); '-' = stdin")
      ->capture_default_str()->type_name("FILE");
  transfer->add_option("--mesh-a", t_mesh_a, "mesh a of the map")->required()->type_name("FILE");
  transfer->add_option("--mesh-b", t_mesh_b, "mesh b of the map")->required()->type_name("FILE");
  transfer->add_option("--cells", t_cells, "INT >= 1: checker cubes along mesh a's longest side")
      ->capture_default_str()->check(CLI::Range(1, 1000));
  pfc::add_render_options(*transfer, to, "1600x800");

  return stage.run([&] {
    if (field->parsed()) {
      pfc::apply_render_options(fo, 800, 800);
      const pfc::MeshFile file = pfc::read_mesh_file(f_input);
      const pfc::Scene scene =
          pfc::run_render_field(file.mesh, pfc::require_field(file, f_field, f_input), f_percentile, f_range);
      stage.log(f_field + " range [" + std::to_string(scene.bar_range.lo) + ", " +
                std::to_string(scene.bar_range.hi) + "] (blue to red)");
      pfc::write_render(scene, fo, false);
    } else if (points->parsed()) {
      pfc::apply_render_options(po, 800, 800);
      const pfc::MeshFile file = pfc::read_mesh_file(p_input);
      const pfc::Scene scene = pfc::run_render_points(file, p_input, p_points, p_saddles, p_field);
      stage.log(std::to_string(scene.meshes[0].marks.size()) + " points");
      pfc::write_render(scene, po, false);
    } else if (transfer->parsed()) {
      pfc::apply_render_options(to, 1600, 800);
      const pfc::DenseMap map = pfc::read_map(t_input);
      const pfc::Mesh mesh_a = pfc::read_mesh(t_mesh_a), mesh_b = pfc::read_mesh(t_mesh_b);
      const pfc::Scene scene = pfc::run_render_transfer(map, t_input, mesh_a, mesh_b, t_cells);
      stage.log("transfer: " + std::to_string(mesh_a.n_vertices()) + " -> " + std::to_string(mesh_b.n_vertices()) +
                " vertices (" + map.orientation + ")");
      pfc::write_render(scene, to, false);
    } else {
      pfc::apply_render_options(mo, 1600, 800);
      const pfc::Matches m = pfc::read_matches(m_input);
      const pfc::Mesh mesh_a = pfc::read_mesh(m_mesh_a), mesh_b = pfc::read_mesh(m_mesh_b);
      const pfc::Scene scene = pfc::run_render_matches(m, m_input, mesh_a, mesh_b, m_eval);
      stage.log(std::to_string(scene.links.size()) + " correspondences (" + m.stage + ")");
      pfc::write_render(scene, mo, true);
    }
  });
}
