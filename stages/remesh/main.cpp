// pfc-remesh: a resolution series of a mesh that keeps the vertex-id ground
// truth: Loop subdivision (finer), quadric decimation with a vertex map
// (coarser), and transfer of a decimated connectivity to another pose.
#include "core/stage.h"
#include "io/mesh_io.h"
#include "io/vertex_map.h"
#include "synthetic/remesh.h"

namespace {

void add_io(CLI::App* app, std::string& input, std::string& output, const std::string& what) {
  app->add_option("input", input, what + "; '-' = stdin")->capture_default_str()->type_name("FILE");
  app->add_option("-o,--output", output,
                  "mesh, format by extension (.off .obj .ply .stl); '-' = OFF on stdout (written atomically)")
      ->capture_default_str()->type_name("FILE");
}

}  // namespace

int main(int argc, char** argv) {
  pfc::Stage stage(
      "remesh",
      "A resolution series of a mesh that keeps vertex ids comparable across poses.\n"
      "  loop:      Loop subdivision, --levels times (x4 faces each). Input vertices keep their\n"
      "             ids (moved by the even rule), edge vertices follow, numbered from the face\n"
      "             list alone: poses with one face list stay in identity correspondence.\n"
      "             Boundaries are creases (cubic B-spline curves).\n"
      "  decimate:  quadric-error halfedge collapses down to --vertices vertices; survivors keep\n"
      "             their positions; --map writes line i = 0-based input id of output vertex i\n"
      "             (the format of pfc-degrade --map and pfc-evaluate --truth).\n"
      "  transfer:  the faces of --like (a decimated pose 0) with the positions of the input\n"
      "             pose at the --map ids: pose k at the decimated resolution, identity\n"
      "             correspondence with the decimated pose 0.",
      argc, argv);
  CLI::App& app = stage.app();
  app.require_subcommand(1);
  app.fallthrough();  // -q / -v after the subcommand too

  // loop
  std::string l_input = "-", l_output = "-";
  pfc::LoopParams loop_params;
  CLI::App* loop = app.add_subcommand("loop", "Loop subdivision");
  add_io(loop, l_input, l_output, "mesh (OFF, OBJ, PLY, STL)");
  loop->add_option("-l,--levels", loop_params.levels, "INT in 0..8: subdivision levels (V' = V + E each)")
      ->capture_default_str()->check(CLI::Range(0, 8));
  std::string l_sym, l_sym_out;
  loop->add_option("--sym", l_sym, "FILE: a vertex map of the input to itself (e.g. TOSCA's cat.sym.txt)")
      ->type_name("FILE");
  loop->add_option("--sym-out", l_sym_out,
                   "FILE: that map carried to the output (edge (a, b) -> edge (sym a, sym b); -1 if none)")
      ->type_name("FILE");
  loop->add_option("--max-vertices", loop_params.max_vertices,
                   "INT >= 1: refuse (exit 1) a result with more vertices")
      ->capture_default_str()->check(CLI::PositiveNumber);

  // decimate
  std::string d_input = "-", d_output = "-", d_map;
  pfc::DecimateParams dec_params;
  CLI::App* dec = app.add_subcommand("decimate", "quadric decimation to a vertex count, with the vertex map");
  add_io(dec, d_input, d_output, "mesh (OFF, OBJ, PLY, STL)");
  dec->add_option("-n,--vertices", dec_params.target_vertices, "INT >= 4: vertices wanted")
      ->required()->check(CLI::Range(4, 2147483647));
  dec->add_option("--map", d_map, "FILE: vertex map output ('-' = stdout if -o is a file)")->type_name("FILE");
  std::string d_sym, d_sym_out;
  dec->add_option("--sym", d_sym, "FILE: a vertex map of the input to itself (e.g. TOSCA's cat.sym.txt)")
      ->type_name("FILE");
  dec->add_option("--sym-out", d_sym_out,
                  "FILE: that map on the output (the image's output vertex, or the one nearest to it)")
      ->type_name("FILE");
  dec->callback([&] {
    if (d_map == "-" && d_output == "-")
      throw CLI::ValidationError("--map", "mesh and map cannot both go to stdout");
  });

  // transfer
  std::string t_input = "-", t_output = "-", t_like, t_map;
  CLI::App* tr = app.add_subcommand("transfer", "the decimated connectivity of --like on another pose");
  add_io(tr, t_input, t_output, "pose with the vertex ids of the mesh --like was decimated from");
  tr->add_option("--like", t_like, "FILE: decimated mesh (pfc-remesh decimate -o)")->required()->type_name("FILE");
  tr->add_option("--map", t_map, "FILE: its vertex map (pfc-remesh decimate --map)")->required()->type_name("FILE");

  // A map of a mesh to itself, read when given.
  auto self_map = [](const std::string& path, const pfc::Mesh& mesh) {
    const int n = static_cast<int>(mesh.n_vertices());
    return path.empty() ? std::vector<int>() : pfc::read_vertex_map(path, n, n);
  };
  return stage.run([&] {
    if (loop->parsed()) {
      const pfc::Mesh mesh = pfc::read_mesh(l_input);
      if (l_sym.empty() != l_sym_out.empty()) throw pfc::Error("give --sym and --sym-out together");
      const pfc::RemeshResult out = pfc::run_remesh_loop(mesh, loop_params, self_map(l_sym, mesh));
      if (!l_sym.empty()) pfc::write_vertex_map(l_sym_out, out.sym);
      stage.log("loop x" + std::to_string(loop_params.levels) + ": " + pfc::mesh_counts(mesh) + " -> " +
                pfc::mesh_counts(out.mesh));
      pfc::write_mesh(l_output, out.mesh);
    } else if (dec->parsed()) {
      const pfc::Mesh mesh = pfc::read_mesh(d_input);
      if (d_sym.empty() != d_sym_out.empty()) throw pfc::Error("give --sym and --sym-out together");
      const pfc::RemeshResult out = pfc::run_remesh_decimate(mesh, dec_params, self_map(d_sym, mesh));
      stage.log("decimate: " + pfc::mesh_counts(mesh) + " -> " + pfc::mesh_counts(out.mesh));
      pfc::write_mesh(d_output, out.mesh);
      if (!d_map.empty()) pfc::write_vertex_map(d_map, out.vertex_map);
      if (!d_sym.empty()) pfc::write_vertex_map(d_sym_out, out.sym);
    } else {
      const pfc::Mesh like = pfc::read_mesh(t_like);
      const pfc::Mesh pose = pfc::read_mesh(t_input);
      const std::vector<int> map = pfc::read_vertex_map(t_map, static_cast<int>(like.n_vertices()),
                                                        static_cast<int>(pose.n_vertices()));
      const pfc::Mesh out = pfc::run_remesh_transfer(like, map, pose, t_map, t_like);
      stage.log("transfer: " + pfc::mesh_counts(out));
      pfc::write_mesh(t_output, out);
    }
  });
}
