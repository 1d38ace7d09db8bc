// pfc-sample: R reference points spread over a mesh by geodesic
// farthest-point sampling (the set Y of the paper, section 3.2).
#include "core/stage.h"
#include "geometry/sample.h"
#include "io/mesh_io.h"
#include "io/samples.h"

int main(int argc, char** argv) {
  pfc::Stage stage("sample",
                   "Reference points by geodesic farthest-point sampling on the largest component\n"
                   "by area (islands and vertices without faces are ignored; \"mesh_components\"\n"
                   "records what was kept). The first point is the vertex farthest from the one\n"
                   "nearest the component's area centroid, then each next\n"
                   "point is the vertex farthest from all points so far (ties: lowest id).\n"
                   "Output: pfc.samples (\"samples\": R 0-based vertex ids in the order chosen,\n"
                   "\"covering_radius\": largest distance to the nearest sample, mesh units).",
                   argc, argv);
  std::string input = "-", output = "-";
  pfc::SampleParams params;
  std::string method = pfc::to_string(params.geodesic);
  stage.add_input(input, "mesh (OFF, OBJ, PLY, STL)");
  stage.add_output(output, "pfc.samples");
  stage.app().add_option("-n,--count", params.count, "INT >= 1: number of samples R")
      ->capture_default_str()->check(CLI::Range(1, 100000000));
  stage.app().add_option("--geodesic", method, "geodesic distance method: fmm | dijkstra")
      ->capture_default_str()->check(CLI::IsMember(pfc::geodesic_method_names()));
  stage.app().add_option("--proxy-vertices", params.proxy_vertices,
                         "INT >= 0: on a mesh of more vertices than this, sample a coarser proxy of about\n"
                         "this many vertices (edge collapses keeping input vertices, as pfc-features\n"
                         "does); the samples are its vertices, ids of the input; 0 = always the mesh")
      ->capture_default_str()->check(CLI::Range(0, 1 << 30));
  return stage.run([&] {
    params.geodesic = pfc::parse_geodesic_method(method);
    const pfc::Mesh mesh = pfc::read_mesh(input);
    const pfc::SampleResult s = pfc::run_sample(mesh, params);
    if (s.components.restricts()) stage.log("warning: " + pfc::component_summary_line(s.components));
    if (static_cast<int>(s.samples.size()) < params.count)
      stage.log("only " + std::to_string(s.samples.size()) + " usable vertices: " +
                std::to_string(s.samples.size()) + " samples");
    pfc::write_samples(output, s, pfc::mesh_info(mesh), stage.producer(params));
    stage.debug(std::to_string(s.samples.size()) + " samples, covering radius " +
                std::to_string(s.covering_radius));
  });
}
