// pfc-render: PNG pictures (headless CPU rasterizer) of a mesh coloured by a
// vertex field, a mesh with marked points, or two meshes side by side with
// their correspondences; optionally the same scene as PLY for MeshLab.
#include <cstdio>

#include "io/atomic_file.h"
#include "io/matches.h"
#include "io/mesh_io.h"
#include "render/render.h"
#include "core/stage.h"

namespace {

// Options every subcommand shares, and where they land.
struct CommonOptions {
  std::string output = "-";
  std::string size;  // "WxH"; empty = the mode's default
  std::string view = "side";
  std::string background = "white";
  std::string hidden = "dim";
  std::string ply;  // scene PLY; empty = none
  pfc::RenderParams params;
};

void add_common(CLI::App* app, CommonOptions& o, const std::string& default_size) {
  app->add_option("-o,--output", o.output, "PNG file; '-' = stdout (written atomically)")
      ->capture_default_str()->type_name("FILE");
  app->add_option("--size", o.size, "WxH, pixels (default " + default_size + ")")->type_name("WxH");
  app->add_option("--view", o.view,
                  "side | other-side | front | back | top | bottom | x,y,z (direction towards the\n"
                  "camera; up is +z, or +y when looking along z; TOSCA meshes are z-up)")
      ->capture_default_str()->type_name("VIEW");
  app->add_option("--background", o.background, "white | black | grey | #rrggbb | r,g,b")
      ->capture_default_str()->type_name("COLOUR");
  app->add_option("--supersample", o.params.supersample, "INT in 1..4: samples per pixel per axis")
      ->capture_default_str()->check(CLI::Range(1, 4));
  app->add_option("--margin", o.params.margin, "REAL in [0, 0.45]: border, fraction of the view")
      ->capture_default_str()->check(CLI::Range(0.0, 0.45));
  app->add_option("--marker-size", o.params.marker_radius,
                  "REAL >= 0, pixels: marker radius (0 = height / 110)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app->add_option("--line-width", o.params.line_width, "REAL >= 0, pixels (0 = height / 400)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app->add_option("--hidden", o.hidden, "marks behind the surface: dim | omit | show")
      ->capture_default_str()->type_name("MODE")->check(CLI::IsMember({"dim", "omit", "show"}));
  app->add_option("--depth-tolerance", o.params.depth_tolerance,
                  "REAL >= 0: a mark is hidden if a surface is nearer by more than this\n"
                  "fraction of the bounding-box diagonal")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app->add_option("--ply", o.ply,
                  "also write the scene as PLY with vertex colours (marks as small spheres);\n"
                  "matches: lines to <FILE without .ply>.lines.ply")
      ->type_name("FILE");
}

// Applies the shared options to the parameters; `default_w`, `default_h` when --size is absent.
void finish(CommonOptions& o, int default_w, int default_h) {
  o.params.width = default_w;
  o.params.height = default_h;
  if (!o.size.empty()) {
    int w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(o.size.c_str(), "%dx%d%c", &w, &h, &tail) != 2)
      throw pfc::Error("bad --size '" + o.size + "' (WxH, e.g. 1600x800)");
    o.params.width = w;
    o.params.height = h;
  }
  o.params.view = pfc::parse_view(o.view);
  o.params.background = pfc::parse_color(o.background);
  o.params.hidden = pfc::parse_hidden_marks(o.hidden);
}

std::string lines_path(const std::string& ply) {
  const std::string stem =
      ply.size() > 4 && ply.compare(ply.size() - 4, 4, ".ply") == 0 ? ply.substr(0, ply.size() - 4) : ply;
  return stem + ".lines.ply";
}

}  // namespace

int main(int argc, char** argv) {
  pfc::Stage stage("render",
                   "Pictures (PNG, software rasterizer, no display needed) of\n"
                   "  field:   a mesh coloured by a vertex field (diverging blue-white-red, colour bar),\n"
                   "  points:  a mesh with critical points or features (minima blue squares, maxima\n"
                   "           red discs, saddles green diamonds; hidden ones dimmed),\n"
                   "  matches: two meshes side by side with correspondences (same colour per pair,\n"
                   "           joined by a line; lines green/orange/red by class with --evaluation).",
                   argc, argv);
  CLI::App& app = stage.app();
  app.require_subcommand(1);

  // field
  CommonOptions fo;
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
  add_common(field, fo, "800x800");

  // points
  CommonOptions po;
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
  add_common(points, po, "800x800");

  // matches
  CommonOptions mo;
  std::string m_input = "-", m_mesh_a, m_mesh_b, m_eval;
  CLI::App* matches = app.add_subcommand("matches", "two meshes side by side with correspondences");
  matches->add_option("input", m_input, "pfc.matches (sigma1, sigma2 or sigma3); '-' = stdin")
      ->capture_default_str()->type_name("FILE");
  matches->add_option("--mesh-a", m_mesh_a, "mesh a (S) of the matches")->required()->type_name("FILE");
  matches->add_option("--mesh-b", m_mesh_b, "mesh b (S~)")->required()->type_name("FILE");
  matches->add_option("--evaluation", m_eval, "pfc.evaluation: colour lines by class")->type_name("FILE");
  add_common(matches, mo, "1600x800");

  return stage.run([&] {
    if (field->parsed()) {
      finish(fo, 800, 800);
      const pfc::MeshFile file = pfc::read_mesh_file(f_input);
      const std::vector<double>& values = pfc::require_field(file, f_field, f_input);
      pfc::FieldRange range = pfc::symmetric_range(values, f_percentile);
      if (!f_range.empty()) {
        char tail = 0;
        if (std::sscanf(f_range.c_str(), "%lf,%lf%c", &range.lo, &range.hi, &tail) != 2 ||
            !(range.hi > range.lo))
          throw pfc::Error("bad --range '" + f_range + "' (LO,HI with LO < HI)");
      }
      stage.log(f_field + " range [" + std::to_string(range.lo) + ", " + std::to_string(range.hi) +
                "] (blue to red)");
      pfc::Scene scene;
      scene.meshes.push_back({&file.mesh, pfc::field_colors(values, range), {}});
      scene.color_bar = true;
      scene.bar_range = range;
      pfc::write_png(fo.output, pfc::render_scene(scene, fo.params));
      if (!fo.ply.empty()) pfc::write_scene_ply(fo.ply, "", scene, fo.params);
    } else if (points->parsed()) {
      finish(po, 800, 800);
      const pfc::MeshFile file = pfc::read_mesh_file(p_input);
      const pfc::json doc = pfc::json::parse(pfc::read_file(p_points), nullptr, false);
      if (doc.is_discarded()) throw pfc::Error("'" + p_points + "': not valid JSON");
      const std::string format = doc.value("format", std::string());
      pfc::read_document(p_points, format, 1);  // envelope and version checks
      pfc::Scene scene;
      pfc::SceneMesh sm{&file.mesh, {}, {}};
      sm.marks = pfc::marks_from_document(doc, pfc::mesh_info(file.mesh), p_points, p_saddles);
      if (!p_field.empty()) {
        const std::vector<double>& values = pfc::require_field(file, p_field, p_input);
        scene.bar_range = pfc::symmetric_range(values, 98);
        sm.colors = pfc::field_colors(values, scene.bar_range);
        scene.color_bar = true;
      }
      stage.log(std::to_string(sm.marks.size()) + " points");
      scene.meshes.push_back(std::move(sm));
      pfc::write_png(po.output, pfc::render_scene(scene, po.params));
      if (!po.ply.empty()) pfc::write_scene_ply(po.ply, "", scene, po.params);
    } else {
      finish(mo, 1600, 800);
      const pfc::Matches m = pfc::read_matches(m_input);
      const pfc::Mesh mesh_a = pfc::read_mesh(m_mesh_a);
      const pfc::Mesh mesh_b = pfc::read_mesh(m_mesh_b);
      pfc::check_mesh(pfc::json{{"mesh", pfc::to_json(m.a.mesh)}}, pfc::mesh_info(mesh_a), m_input);
      pfc::check_mesh(pfc::json{{"mesh", pfc::to_json(m.b.mesh)}}, pfc::mesh_info(mesh_b), m_input);
      pfc::json ev;
      if (!m_eval.empty()) ev = pfc::read_document(m_eval, "pfc.evaluation", 1);
      pfc::MatchMarks mm = pfc::marks_from_matches(m, m_eval.empty() ? nullptr : &ev, m_eval);
      pfc::Scene scene;
      scene.meshes.push_back({&mesh_a, {}, std::move(mm.a)});
      scene.meshes.push_back({&mesh_b, {}, std::move(mm.b)});
      scene.links = std::move(mm.links);
      stage.log(std::to_string(scene.links.size()) + " correspondences (" + m.stage + ")");
      pfc::write_png(mo.output, pfc::render_scene(scene, mo.params));
      if (!mo.ply.empty()) pfc::write_scene_ply(mo.ply, lines_path(mo.ply), scene, mo.params);
    }
  });
}
