// pfc-shape: test surfaces with known answers, so demos and tests need no data.
#include "io/mesh_io.h"
#include "synthetic/shape.h"
#include "core/stage.h"

int main(int argc, char** argv) {
  pfc::Stage stage("shape",
                   "Generate a test surface: icosphere, ellipsoid, torus, grid, or creature (a\n"
                   "near-isometric pair: --pose 0 and --pose 1 have the same vertex ids, so the\n"
                   "ground truth is the identity). Output format follows the -o extension\n"
                   "(.off .obj .ply .stl; OFF on stdout).",
                   argc, argv);
  std::string kind, output = "-";
  double radius = 1, major = 2, minor = 0.7, size = 1, jitter = 0;
  int subdivisions = 4, nu = 96, nv = 48, n = 33, pose = 0;
  unsigned long long seed = 1;
  stage.app().add_option("shape", kind, "icosphere | ellipsoid | torus | grid | creature")
      ->required()->check(CLI::IsMember(pfc::shape_names()));
  stage.add_output(output, "mesh file");
  auto& app = stage.app();
  app.add_option("--radius", radius, "REAL > 0: icosphere radius")->capture_default_str()->check(CLI::PositiveNumber);
  std::vector<double> axes{1.5, 1.0, 0.7};
  app.add_option("--axes", axes, "3 REAL > 0: ellipsoid semi-axes")->expected(3)->capture_default_str();
  app.add_option("--major", major, "REAL > 0: torus major radius R")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--minor", minor, "REAL > 0: torus minor radius r < R")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--nu", nu, "INT >= 3: torus segments around the axis")->capture_default_str()->check(CLI::Range(3, 100000));
  app.add_option("--nv", nv, "INT >= 3: torus segments around the tube")->capture_default_str()->check(CLI::Range(3, 100000));
  app.add_option("--size", size, "REAL > 0: grid side length")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--n", n, "INT >= 2: grid vertices per side")->capture_default_str()->check(CLI::Range(2, 100000));
  app.add_option("--subdivisions", subdivisions, "INT 0..8: icosphere/ellipsoid/creature subdivision level")
      ->capture_default_str()->check(CLI::Range(0, 8));
  app.add_option("--pose", pose, "INT 0..6: creature pose (bend of pose x 25 degrees)")->capture_default_str()->check(CLI::Range(0, 6));
  app.add_option("--jitter", jitter, "REAL >= 0: random vertex offsets up to this fraction of the mean edge length")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--seed", seed, "INT: seed for --jitter")->capture_default_str();
  return stage.run([&] {
    pfc::Mesh mesh;
    if (kind == "icosphere") mesh = pfc::make_icosphere(radius, subdivisions);
    else if (kind == "ellipsoid") {
      if (!(axes[0] > 0 && axes[1] > 0 && axes[2] > 0)) throw pfc::Error("--axes must be positive");
      mesh = pfc::make_ellipsoid(axes[0], axes[1], axes[2], subdivisions);
    } else if (kind == "torus") {
      if (!(minor < major)) throw pfc::Error("--minor must be smaller than --major");
      mesh = pfc::make_torus(major, minor, nu, nv);
    } else if (kind == "grid") mesh = pfc::make_grid(size, n);
    else mesh = pfc::make_creature(pose, subdivisions);
    if (jitter > 0) pfc::jitter(mesh, jitter, seed);
    pfc::write_mesh(output, mesh);
  });
}
