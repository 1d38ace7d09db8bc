// pfc-sample: R reference points spread over a mesh by geodesic
// farthest-point sampling (the set Y of the paper, section 3.2).
#include "geometry/geodesic.h"
#include "io/mesh_io.h"
#include "geometry/proxy.h"
#include "geometry/sample.h"
#include "core/stage.h"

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
  int proxy_vertices = 50000;
  stage.app().add_option("--proxy-vertices", proxy_vertices,
                         "INT >= 0: on a mesh of more vertices than this, sample a coarser proxy of about\n"
                         "this many vertices (edge collapses keeping input vertices, as pfc-features\n"
                         "does); the samples are its vertices, ids of the input; 0 = always the mesh")
      ->capture_default_str()->check(CLI::Range(0, 1 << 30));
  return stage.run([&] {
    pfc::GeodesicParams gp;
    gp.method = pfc::parse_geodesic_method(method);
    const pfc::Mesh mesh = pfc::read_mesh(input);
    pfc::Sampling s;
    pfc::json proxy_info = nullptr, proxy_doc = nullptr;
    if (proxy_vertices > 0 && static_cast<int>(mesh.n_vertices()) > proxy_vertices) {
      const pfc::GeodesicProxy proxy = pfc::make_geodesic_proxy(mesh, std::max(4, proxy_vertices));
      const pfc::GeodesicSolver solver(proxy.mesh, gp);
      s = pfc::farthest_point_samples(solver, proxy.mesh, params);
      for (int& v : s.samples) v = proxy.kept[v];  // proxy vertices are input vertices
      s.distance.clear();
      proxy_info = {{"n_vertices", proxy.mesh.n_vertices()}, {"n_faces", proxy.mesh.n_faces()}};
      // The proxy itself, for pfc-features to reuse instead of building it again.
      std::vector<int> faces;
      faces.reserve(proxy.mesh.n_faces() * 3);
      for (auto f : proxy.mesh.faces())
        for (auto v : proxy.mesh.fv_range(f)) faces.push_back(v.idx());
      proxy_doc = {{"vertices", proxy.kept}, {"faces", faces}};
    } else {
      const pfc::GeodesicSolver solver(mesh, gp);
      s = pfc::farthest_point_samples(solver, mesh, params);
    }
    if (static_cast<int>(s.samples.size()) < params.count)
      stage.log("only " + std::to_string(s.samples.size()) + " usable vertices: " +
                std::to_string(s.samples.size()) + " samples");
    const pfc::json pj{{"count", params.count},
                       {"geodesic", method},
                       {"proxy_vertices", proxy_vertices},
                       {"proxy", proxy_info}};
    const pfc::MeshInfo info = pfc::mesh_info(mesh);
    pfc::json doc = pfc::make_envelope("pfc.samples", 1, stage.producer(pj), &info);
    doc["count"] = s.samples.size();
    doc["samples"] = s.samples;
    doc["covering_radius"] = s.covering_radius;
    if (!proxy_doc.is_null()) doc["proxy"] = proxy_doc;
    pfc::write_document(output, doc);
    stage.debug(std::to_string(s.samples.size()) + " samples, covering radius " +
                std::to_string(s.covering_radius));
  });
}
