#include "io/samples.h"

#include "core/error.h"

namespace pfc {

void write_samples(const std::string& path, const SampleResult& s, const MeshInfo& mesh,
                   Producer producer) {
  json proxy_info = nullptr, proxy = nullptr;
  if (s.has_proxy) {
    proxy_info = {{"n_vertices", s.proxy_vertices.size()}, {"n_faces", s.proxy_faces.size()}};
    std::vector<int> faces;
    faces.reserve(s.proxy_faces.size() * 3);
    for (const auto& f : s.proxy_faces) faces.insert(faces.end(), f.begin(), f.end());
    proxy = {{"vertices", s.proxy_vertices}, {"faces", faces}};
  }
  producer.params["proxy"] = proxy_info;
  json doc = make_envelope("pfc.samples", 1, producer, &mesh);
  doc["count"] = s.samples.size();
  doc["samples"] = s.samples;
  doc["covering_radius"] = s.covering_radius;
  if (!proxy.is_null()) doc["proxy"] = proxy;
  if (s.has_components) doc["mesh_components"] = to_json(s.components);
  write_document(path, doc);
}

SampleResult read_samples(const std::string& path, const MeshInfo& mesh) {
  const json doc = read_document(path, "pfc.samples", 1);
  check_mesh(doc, mesh, path);
  SampleResult s;
  s.source = path;
  const json& sj = require(doc, "samples", path);
  if (!sj.is_array()) throw Error(path + ": \"samples\" must be an array");
  for (const json& v : sj) {
    if (!v.is_number_integer()) throw Error(path + ": a sample is not an integer");
    s.samples.push_back(v.get<int>());
  }
  if (s.samples.empty()) throw Error(path + ": no samples");
  for (int v : s.samples)
    if (v < 0 || v >= mesh.n_vertices)
      throw Error(path + ": sample vertex " + std::to_string(v) + " out of range [0, " +
                  std::to_string(mesh.n_vertices) + ")");
  if (doc.contains("covering_radius") && doc["covering_radius"].is_number())
    s.covering_radius = doc["covering_radius"].get<double>();
  if (const auto c = components_from_document(doc, path)) {
    s.components = *c;
    s.has_components = true;
  }
  if (doc.contains("proxy")) {
    s.has_proxy = true;
    const json& pj = doc["proxy"];
    const json& pv = require(pj, "vertices", path);
    const json& pf = require(pj, "faces", path);
    if (!pv.is_array() || !pf.is_array() || pf.size() % 3 != 0)
      throw Error(path + ": \"proxy\" needs arrays \"vertices\" and \"faces\" (3 ids a face)");
    s.proxy_vertices.reserve(pv.size());
    for (const json& v : pv) {
      if (!v.is_number_integer()) throw Error(path + ": a proxy vertex is not an integer");
      s.proxy_vertices.push_back(v.get<int>());
    }
    s.proxy_faces.resize(pf.size() / 3);
    for (size_t i = 0; i < pf.size(); ++i) {
      if (!pf[i].is_number_integer()) throw Error(path + ": a proxy face id is not an integer");
      s.proxy_faces[i / 3][i % 3] = pf[i].get<int>();
    }
  }
  return s;
}

}  // namespace pfc
