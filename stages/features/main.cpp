// pfc-features: the feature vectors of the paper's section 3.2 and the
// geodesic distances between the feature points.
#include "core/stage.h"
#include "io/matches.h"
#include "io/mesh_io.h"
#include "io/persistence.h"
#include "io/samples.h"
#include "matching/features.h"

int main(int argc, char** argv) {
  pfc::Stage stage("features",
                   "Feature vectors: for each feature point x, f(x, y) = 1 / (1 + g(x, y) / s) over\n"
                   "the samples y, sorted non-decreasing, with s = sqrt(surface area); and the\n"
                   "|X| x |X| geodesic distances between the feature points (mesh units,\n"
                   "symmetrised, null between components). On a mesh of several components only\n"
                   "the largest by area is used: feature points and samples elsewhere are left out\n"
                   "and s is the square root of its area (\"mesh_components\" records it).\n"
                   "Output: pfc.descriptors (\"features\" as in the input, same order; \"scale\";\n"
                   "\"vectors\"; \"geodesics\"; \"geodesics_unit\": \"mesh\"; \"samples\").",
                   argc, argv);
  std::string input = "-", output = "-", mesh_path, samples_path;
  pfc::FeaturesParams params;
  std::string method = pfc::to_string(params.geodesic);
  stage.add_input(input, "pfc.persistence (feature points, from pfc-persistence)");
  stage.add_output(output, "pfc.descriptors");
  stage.app().add_option("--mesh", mesh_path, "FILE: the mesh the features and samples refer to")
      ->required()->type_name("FILE");
  stage.app().add_option("--samples", samples_path, "FILE: pfc.samples (from pfc-sample)")
      ->required()->type_name("FILE");
  stage.app().add_option("--geodesic", method, "geodesic distance method: fmm | dijkstra")
      ->capture_default_str()->check(CLI::IsMember(pfc::geodesic_method_names()));
  stage.app().add_option("--threads", params.threads,
                         "INT >= 0: worker threads, 0 = all cores (does not change the output)")
      ->capture_default_str()->check(CLI::Range(0, 1024));
  stage.app().add_option("--observers", params.observers,
                         "INT >= 0: the first this many samples are observers, from which the distances\n"
                         "and directions of the geodesics to every feature point are recorded")
      ->capture_default_str()->check(CLI::Range(0, 1000000));
  stage.app().add_option("--proxy-vertices", params.proxy_vertices,
                         "INT >= 0: on a mesh of more vertices than this, the distance fields run on a\n"
                         "coarser proxy of about this many vertices (edge collapses keeping input\n"
                         "vertices), and each feature point and sample is represented by its proxy\n"
                         "vertex; 0 = always on the mesh itself")
      ->capture_default_str()->check(CLI::Range(0, 1 << 30));
  return stage.run([&] {
    if (input == "-" && (mesh_path == "-" || samples_path == "-"))
      throw pfc::Error("only one input can be stdin");
    params.geodesic = pfc::parse_geodesic_method(method);
    const pfc::Mesh mesh = pfc::read_mesh(mesh_path);
    const pfc::MeshInfo info = pfc::mesh_info(mesh);
    const pfc::FeaturePoints features = pfc::read_feature_points(input, info);
    const pfc::SampleResult samples = pfc::read_samples(samples_path, info);
    const pfc::FeaturesResult r = pfc::run_features(mesh, features.vertices, samples, params);
    if (r.components.restricts())
      stage.log("warning: " + pfc::component_summary_line(r.components) + "; " +
                std::to_string(r.n_ignored_features) + " feature points and " + std::to_string(r.n_ignored_samples) +
                " samples there left out");
    if (r.proxy_n_vertices > 0)
      stage.debug("distances on a proxy of " + std::to_string(r.proxy_n_vertices) + " vertices");
    pfc::write_descriptors(output, features, samples, r, info, stage.producer(params));
    stage.debug(std::to_string(features.vertices.size()) + " features x " +
                std::to_string(samples.samples.size()) + " samples, scale " +
                std::to_string(r.descriptors.scale));
  });
}
