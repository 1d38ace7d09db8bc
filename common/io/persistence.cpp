#include "io/persistence.h"

#include "core/error.h"

namespace pfc {

void write_persistence(const std::string& path, const PersistenceRun& run, const PersistenceParams& params,
                       const std::string& field_name, const json& mesh, const Producer& producer,
                       const std::optional<ComponentSummary>& components) {
  json doc = make_envelope("pfc.persistence", 1, producer, nullptr);
  doc["mesh"] = mesh;
  add_persistence_payload(doc, run.persistence, run.features, run.scale, params, field_name);
  if (components) doc["mesh_components"] = to_json(*components);
  write_document(path, doc);
}

FeaturePoints read_feature_points(const std::string& path, const MeshInfo& mesh) {
  json doc = read_document(path, "pfc.persistence", 1);
  check_mesh(doc, mesh, path);
  FeaturePoints out;
  out.entries = require(doc, "features", path);
  if (!out.entries.is_array()) throw Error(path + ": \"features\" must be an array");
  for (const json& f : out.entries) {
    const json& v = require(f, "vertex", path);
    if (!v.is_number_integer()) throw Error(path + ": a feature \"vertex\" is not an integer");
    out.vertices.push_back(v.get<int>());
  }
  for (int v : out.vertices)
    if (v < 0 || v >= mesh.n_vertices)
      throw Error(path + ": feature vertex " + std::to_string(v) + " out of range [0, " +
                  std::to_string(mesh.n_vertices) + ")");
  return out;
}

int restrict_feature_points(FeaturePoints& points, const std::vector<char>& kept) {
  FeaturePoints out;
  out.entries = json::array();
  for (size_t i = 0; i < points.vertices.size(); ++i) {
    const int v = points.vertices[i];
    if (v >= 0 && v < static_cast<int>(kept.size()) && kept[v]) {
      out.vertices.push_back(v);
      out.entries.push_back(points.entries[i]);
    }
  }
  const int dropped = static_cast<int>(points.vertices.size() - out.vertices.size());
  if (dropped > 0) points = std::move(out);
  return dropped;
}

}  // namespace pfc
