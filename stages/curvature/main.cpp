// pfc-curvature: per-vertex Gaussian curvature of a mesh, written as PLY with
// the vertex properties gauss_curv and mean_curv (and quality = gauss_curv).
#include "core/stage.h"
#include "geometry/curvature.h"
#include "io/mesh_io.h"

int main(int argc, char** argv) {
  pfc::Stage stage("curvature",
                   "Per-vertex Gaussian curvature by least-squares quadric fitting (or angle defect).\n"
                   "Output: the mesh as PLY with float vertex properties gauss_curv, mean_curv and\n"
                   "quality (= gauss_curv, so MeshLab colours by it); faces consistently oriented.",
                   argc, argv);
  std::string input = "-", output = "-", method = "quadric";
  bool ascii = false;
  pfc::CurvatureParams params;
  stage.add_input(input, "mesh (OFF, OBJ, PLY, STL)");
  stage.add_output(output, "curvature PLY");
  stage.app().add_option("--method", method, "estimator: quadric | angle-defect")
      ->capture_default_str()->check(CLI::IsMember({"quadric", "angle-defect"}));
  stage.app().add_option("--radius", params.radius,
                         "REAL > 0: neighbourhood radius as a fraction of sqrt(surface area)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  stage.app().add_option("--min-points", params.min_points,
                         "INT >= 6: grow the neighbourhood by rings until it has this many points")
      ->capture_default_str()->check(CLI::Range(6, 100000));
  stage.app().add_flag("--area-weights,!--no-area-weights", params.area_weights,
                       "weigh each point of a fit by the surface area it stands for, tapered over a\n"
                       "ball of sqrt(2) times the radius (meshing-independent), instead of 1 inside it")
      ->capture_default_str();
  stage.app().add_option("--max-ball-points", params.max_ball_points,
                         "INT >= 0: a mesh so dense that a ball holds more vertices is fitted through\n"
                         "cluster centroids (keeps the pass linear); 0 = never")
      ->capture_default_str()->check(CLI::Range(0, 100000000));
  stage.app().add_option("--threads", params.threads,
                         "INT >= 0: worker threads, 0 = all cores (does not change the output)")
      ->capture_default_str()->check(CLI::Range(0, 1024));
  stage.app().add_flag("--ascii", ascii, "write ASCII PLY instead of binary");
  return stage.run([&] {
    params.method = pfc::parse_curvature_method(method);
    pfc::MeshFile file = pfc::read_mesh_file(input);
    if (file.report.n_flipped_faces || file.report.n_dropped_faces)
      stage.log("oriented " + std::to_string(file.report.n_flipped_faces) + " faces, dropped " +
                std::to_string(file.report.n_dropped_faces) + " degenerate or duplicate faces");
    const pfc::CurvatureResult res = pfc::run_curvature(file.mesh, params);
    stage.debug("radius " + std::to_string(res.radius_mesh_units) + " mesh units, area " +
                std::to_string(res.area) + (res.clustered ? ", fitted through cluster centroids" : ""));
    pfc::write_mesh_ply(output, file.mesh, {{"gauss_curv", res.gauss}, {"mean_curv", res.mean}},
                        "gauss_curv", ascii);
  });
}
