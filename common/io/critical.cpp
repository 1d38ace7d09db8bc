#include "io/critical.h"

#include "io/mesh_io.h"

namespace pfc {

void write_critical(const std::string& path, const CriticalResult& result, const std::vector<double>& field,
                    const CriticalParams& params, const Mesh& mesh, const Producer& producer) {
  const MeshInfo info = mesh_info(mesh);
  json doc = make_envelope("pfc.critical", 1, producer, &info);
  add_critical_payload(doc, result.complex, result.morse, field, params.field, mesh);
  doc["mesh_components"] = to_json(result.components);
  doc["mesh_components"]["n_critical_ignored"] = result.n_ignored_cells;
  write_document(path, doc);
}

CriticalFile read_critical(const std::string& path, const std::string& mesh_path) {
  const json doc = read_document(path, "pfc.critical", 1);
  if (!mesh_path.empty()) check_mesh(doc, mesh_info(read_mesh(mesh_path)), path);
  CriticalFile out;
  out.content = critical_from_json(doc, path);
  out.mesh = require(doc, "mesh", path);
  out.components = components_from_document(doc, path);
  return out;
}

}  // namespace pfc
