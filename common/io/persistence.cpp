#include "io/persistence.h"

#include "core/error.h"

namespace pfc {

void write_persistence(const std::string& path, const PersistenceRun& run, const PersistenceParams& params,
                       const std::string& field_name, const json& mesh, const Producer& producer) {
  json doc = make_envelope("pfc.persistence", 1, producer, nullptr);
  doc["mesh"] = mesh;
  add_persistence_payload(doc, run.persistence, run.features, run.scale, params, field_name);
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

}  // namespace pfc
