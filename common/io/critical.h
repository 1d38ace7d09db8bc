#pragma once
// pfc.critical files (from pfc-critical, read by pfc-persistence and
// pfc-render points). The payload keys: see add_critical_payload in
// topology/critical.h, plus "mesh_components" (io/components.h) with
// "n_critical_ignored": the critical cells left out on ignored components and
// stray vertices. producer.params: {"field": NAME}.
#include <optional>
#include <string>

#include "io/components.h"
#include "io/envelope.h"
#include "topology/critical.h"

namespace pfc {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(CriticalParams, field)

// Writes the critical cells of `result` for `field` (#V values of the field
// params.field) on `mesh`, atomically ("-" = stdout).
void write_critical(const std::string& path, const CriticalResult& result, const std::vector<double>& field,
                    const CriticalParams& params, const Mesh& mesh, const Producer& producer);

// A pfc.critical file read back, with its mesh block as recorded.
struct CriticalFile {
  CriticalDocument content;
  json mesh;  // {"n_vertices", "n_faces", "fingerprint"}
  std::optional<ComponentSummary> components;  // its "mesh_components" (none in older files)
};
// Reads a pfc.critical file; when `mesh_path` is not empty, checks its
// fingerprint against that mesh (read after the file). Throws pfc::Error.
CriticalFile read_critical(const std::string& path, const std::string& mesh_path = "");

}  // namespace pfc
