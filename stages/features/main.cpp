// pfc-features: the feature vectors of the paper's section 3.2 and the
// geodesic distances between the feature points.
#include <array>
#include <string>
#include <vector>

#include "matching/features.h"
#include "geometry/geodesic.h"
#include "io/mesh_io.h"
#include "geometry/proxy.h"
#include "core/stage.h"

int main(int argc, char** argv) {
  pfc::Stage stage("features",
                   "Feature vectors: for each feature point x, f(x, y) = 1 / (1 + g(x, y) / s) over\n"
                   "the samples y, sorted non-decreasing, with s = sqrt(surface area); and the\n"
                   "|X| x |X| geodesic distances between the feature points (mesh units,\n"
                   "symmetrised, null between components).\n"
                   "Output: pfc.descriptors (\"features\" as in the input, same order; \"scale\";\n"
                   "\"vectors\"; \"geodesics\"; \"geodesics_unit\": \"mesh\"; \"samples\").",
                   argc, argv);
  std::string input = "-", output = "-", mesh_path, samples_path;
  std::string method = pfc::to_string(pfc::GeodesicParams{}.method);
  pfc::DescriptorParams params;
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
  int proxy_vertices = 50000;
  stage.app().add_option("--proxy-vertices", proxy_vertices,
                         "INT >= 0: on a mesh of more vertices than this, the distance fields run on a\n"
                         "coarser proxy of about this many vertices (edge collapses keeping input\n"
                         "vertices), and each feature point and sample is represented by its proxy\n"
                         "vertex; 0 = always on the mesh itself")
      ->capture_default_str()->check(CLI::Range(0, 1 << 30));
  return stage.run([&] {
    if (input == "-" && (mesh_path == "-" || samples_path == "-"))
      throw pfc::Error("only one input can be stdin");
    pfc::GeodesicParams gp;
    gp.method = pfc::parse_geodesic_method(method);
    const pfc::Mesh mesh = pfc::read_mesh(mesh_path);
    const pfc::MeshInfo info = pfc::mesh_info(mesh);
    const pfc::json persistence = pfc::read_document(input, "pfc.persistence", 1);
    pfc::check_mesh(persistence, info, input);
    const pfc::json samples_doc = pfc::read_document(samples_path, "pfc.samples", 1);
    pfc::check_mesh(samples_doc, info, samples_path);

    const pfc::json& features = pfc::require(persistence, "features", input);
    if (!features.is_array()) throw pfc::Error(input + ": \"features\" must be an array");
    std::vector<int> feature_vertices;
    for (const pfc::json& f : features) {
      const pfc::json& v = pfc::require(f, "vertex", input);
      if (!v.is_number_integer()) throw pfc::Error(input + ": a feature \"vertex\" is not an integer");
      feature_vertices.push_back(v.get<int>());
    }
    const pfc::json& sj = pfc::require(samples_doc, "samples", samples_path);
    if (!sj.is_array()) throw pfc::Error(samples_path + ": \"samples\" must be an array");
    std::vector<int> samples;
    for (const pfc::json& v : sj) {
      if (!v.is_number_integer()) throw pfc::Error(samples_path + ": a sample is not an integer");
      samples.push_back(v.get<int>());
    }
    if (samples.empty()) throw pfc::Error(samples_path + ": no samples");

    for (int v : feature_vertices)
      if (v < 0 || v >= static_cast<int>(mesh.n_vertices()))
        throw pfc::Error(input + ": feature vertex " + std::to_string(v) + " out of range [0, " +
                         std::to_string(mesh.n_vertices()) + ")");
    for (int v : samples)
      if (v < 0 || v >= static_cast<int>(mesh.n_vertices()))
        throw pfc::Error(samples_path + ": sample vertex " + std::to_string(v) + " out of range [0, " +
                         std::to_string(mesh.n_vertices()) + ")");
    pfc::DescriptorResult d;
    pfc::json proxy_info = nullptr;
    if (proxy_vertices > 0 && static_cast<int>(mesh.n_vertices()) > proxy_vertices) {
      // The proxy pfc-sample made and recorded, or one built here.
      std::string source = "built";
      pfc::GeodesicProxy proxy;
      if (samples_doc.contains("proxy")) {
        const pfc::json& pj = samples_doc["proxy"];
        const pfc::json& pv = pfc::require(pj, "vertices", samples_path);
        const pfc::json& pf = pfc::require(pj, "faces", samples_path);
        if (!pv.is_array() || !pf.is_array() || pf.size() % 3 != 0)
          throw pfc::Error(samples_path + ": \"proxy\" needs arrays \"vertices\" and \"faces\" (3 ids a face)");
        std::vector<int> kept;
        kept.reserve(pv.size());
        for (const pfc::json& v : pv) {
          if (!v.is_number_integer()) throw pfc::Error(samples_path + ": a proxy vertex is not an integer");
          kept.push_back(v.get<int>());
        }
        std::vector<std::array<int, 3>> faces(pf.size() / 3);
        for (size_t i = 0; i < pf.size(); ++i) {
          if (!pf[i].is_number_integer()) throw pfc::Error(samples_path + ": a proxy face id is not an integer");
          faces[i / 3][i % 3] = pf[i].get<int>();
        }
        try {
          proxy = pfc::proxy_from_parts(mesh, std::move(kept), faces);
        } catch (const pfc::Error& e) {
          throw pfc::Error(samples_path + ": " + e.what());
        }
        source = "samples";
      } else {
        proxy = pfc::make_geodesic_proxy(mesh, std::max(4, proxy_vertices));
      }
      auto represent = [&](std::vector<int> ids) {
        for (int& v : ids) v = proxy.represent[v];
        return ids;
      };
      pfc::DescriptorParams pp = params;
      pp.scale = pfc::descriptor_scale(mesh);
      const pfc::GeodesicSolver solver(proxy.mesh, gp);
      d = pfc::compute_descriptors(solver, proxy.mesh, represent(feature_vertices), represent(samples), pp);
      proxy_info = {{"n_vertices", proxy.mesh.n_vertices()}, {"n_faces", proxy.mesh.n_faces()}, {"from", source}};
      stage.debug("distances on a proxy of " + std::to_string(proxy.mesh.n_vertices()) + " vertices");
    } else {
      const pfc::GeodesicSolver solver(mesh, gp);
      d = pfc::compute_descriptors(solver, mesh, feature_vertices, samples, params);
    }

    const pfc::json pj{{"geodesic", method},
                       {"scale", "sqrt_surface_area"},
                       {"observers", params.observers},
                       {"proxy_vertices", proxy_vertices},
                       {"proxy", proxy_info}};
    pfc::json doc = pfc::make_envelope("pfc.descriptors", 1, stage.producer(pj), &info);
    doc["features"] = features;
    doc["scale"] = d.scale;
    doc["scale_definition"] = "sqrt_surface_area";
    doc["vectors"] = d.vectors;
    pfc::json geo = pfc::json::array();
    for (const auto& row : d.geodesics) {
      pfc::json r = pfc::json::array();
      for (double g : row) r.push_back(g == pfc::kUnreachable ? pfc::json(nullptr) : pfc::json(g));
      geo.push_back(r);
    }
    doc["geodesics"] = geo;
    auto rows = [](const std::vector<std::vector<double>>& matrix) {
      pfc::json arr = pfc::json::array();
      for (const auto& row : matrix) {
        pfc::json r = pfc::json::array();
        for (double g : row) r.push_back(g == pfc::kUnreachable ? pfc::json(nullptr) : pfc::json(g));
        arr.push_back(r);
      }
      return arr;
    };
    doc["bearings"] = rows(d.bearings);
    if (!d.observer_distances.empty() && !d.observer_distances.front().empty()) {
      doc["observer_distances"] = rows(d.observer_distances);
      doc["observer_bearings"] = rows(d.observer_bearings);
    }
    doc["geodesics_unit"] = "mesh";
    doc["samples"] = samples;
    pfc::write_document(output, doc);
    stage.debug(std::to_string(feature_vertices.size()) + " features x " +
                std::to_string(samples.size()) + " samples, scale " + std::to_string(d.scale));
  });
}
