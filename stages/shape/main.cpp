// pfc-shape: test surfaces with known answers, so demos and tests need no data.
#include "core/stage.h"
#include "io/mesh_io.h"
#include "synthetic/shape.h"

int main(int argc, char** argv) {
  pfc::Stage stage("shape",
                   "Generate a test surface: icosphere, ellipsoid, torus, grid, or creature (a\n"
                   "near-isometric pair: --pose 0 and --pose 1 have the same vertex ids, so the\n"
                   "ground truth is the identity). Output format follows the -o extension\n"
                   "(.off .obj .ply .stl; OFF on stdout).",
                   argc, argv);
  std::string output = "-";
  pfc::ShapeParams p;
  stage.app().add_option("shape", p.shape, "icosphere | ellipsoid | torus | grid | creature")
      ->required()->check(CLI::IsMember(pfc::shape_names()));
  stage.add_output(output, "mesh file");
  auto& app = stage.app();
  app.add_option("--radius", p.radius, "REAL > 0: icosphere radius")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--axes", p.axes, "3 REAL > 0: ellipsoid semi-axes")->expected(3)->capture_default_str();
  app.add_option("--major", p.major, "REAL > 0: torus major radius R")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--minor", p.minor, "REAL > 0: torus minor radius r < R")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--nu", p.nu, "INT >= 3: torus segments around the axis")->capture_default_str()->check(CLI::Range(3, 100000));
  app.add_option("--nv", p.nv, "INT >= 3: torus segments around the tube")->capture_default_str()->check(CLI::Range(3, 100000));
  app.add_option("--size", p.size, "REAL > 0: grid side length")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--n", p.n, "INT >= 2: grid vertices per side")->capture_default_str()->check(CLI::Range(2, 100000));
  app.add_option("--subdivisions", p.subdivisions, "INT 0..8: icosphere/ellipsoid/creature subdivision level")
      ->capture_default_str()->check(CLI::Range(0, 8));
  app.add_option("--pose", p.pose, "INT 0..6: creature pose (bend of pose x 25 degrees)")->capture_default_str()->check(CLI::Range(0, 6));
  app.add_option("--jitter", p.jitter, "REAL >= 0: random vertex offsets up to this fraction of the mean edge length")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--seed", p.seed, "INT: seed for --jitter")->capture_default_str();
  return stage.run([&] { pfc::write_mesh(output, pfc::run_shape(p)); });
}
