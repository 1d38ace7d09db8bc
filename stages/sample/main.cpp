// pfc-sample: R reference points spread over a mesh by geodesic
// farthest-point sampling (the set Y of the paper, section 3.2).
#include "geodesic.h"
#include "mesh_io.h"
#include "sampling.h"
#include "stage.h"

int main(int argc, char** argv) {
  pfc::Stage stage("sample",
                   "Reference points by geodesic farthest-point sampling. The first point of\n"
                   "each component is the vertex farthest from the one nearest its area centroid;\n"
                   "every component is sampled (largest first), then each next point is the\n"
                   "vertex farthest from all points so far (ties: lowest id).\n"
                   "Output: pfc.samples (\"samples\": R 0-based vertex ids in the order chosen,\n"
                   "\"covering_radius\": largest distance to the nearest sample, mesh units).",
                   argc, argv);
  std::string input = "-", output = "-";
  std::string method = pfc::to_string(pfc::GeodesicParams{}.method);
  pfc::SamplingParams params;
  stage.add_input(input, "mesh (OFF, OBJ, PLY, STL)");
  stage.add_output(output, "pfc.samples");
  stage.app().add_option("-n,--count", params.count, "INT >= 1: number of samples R")
      ->capture_default_str()->check(CLI::Range(1, 100000000));
  stage.app().add_option("--geodesic", method, "geodesic distance method: fmm | dijkstra")
      ->capture_default_str()->check(CLI::IsMember(pfc::geodesic_method_names()));
  return stage.run([&] {
    pfc::GeodesicParams gp;
    gp.method = pfc::parse_geodesic_method(method);
    const pfc::Mesh mesh = pfc::read_mesh(input);
    const pfc::GeodesicSolver solver(mesh, gp);
    const pfc::Sampling s = pfc::farthest_point_samples(solver, mesh, params);
    if (static_cast<int>(s.samples.size()) < params.count)
      stage.log("only " + std::to_string(s.samples.size()) + " usable vertices: " +
                std::to_string(s.samples.size()) + " samples");
    const pfc::json pj{{"count", params.count}, {"geodesic", method}};
    const pfc::MeshInfo info = pfc::mesh_info(mesh);
    pfc::json doc = pfc::make_envelope("pfc.samples", 1, stage.producer(pj), &info);
    doc["count"] = s.samples.size();
    doc["samples"] = s.samples;
    doc["covering_radius"] = s.covering_radius;
    pfc::write_document(output, doc);
    stage.debug(std::to_string(s.samples.size()) + " samples, covering radius " +
                std::to_string(s.covering_radius));
  });
}
