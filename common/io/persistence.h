#pragma once
// pfc.persistence files (from pfc-persistence, read by pfc-features and
// pfc-render points). The payload keys: see add_persistence_payload in
// topology/persistence.h, plus "mesh_components" (io/components.h) copied
// from the pfc.critical file when it has one (the feature points are on the
// kept component only). producer.params: {"kappa", "min_separation",
// "scale_high_quantile", "scale_low_quantile"}.
#include <optional>
#include <string>
#include <vector>

#include "io/components.h"
#include "io/envelope.h"
#include "topology/persistence.h"

namespace pfc {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(PersistenceParams, kappa, scale_low_quantile, scale_high_quantile,
                                   min_separation)

// Writes the persistence of a pfc.critical file's field (`field_name`) with
// that file's mesh block `mesh` and component record `components` (none: no
// record), atomically ("-" = stdout).
void write_persistence(const std::string& path, const PersistenceRun& run, const PersistenceParams& params,
                       const std::string& field_name, const json& mesh, const Producer& producer,
                       const std::optional<ComponentSummary>& components = std::nullopt);

// The feature points X of a pfc.persistence file, as pfc-features reads them.
struct FeaturePoints {
  std::vector<int> vertices;  // |X| 0-based vertex ids, in the file's order
  json entries;               // the "features" array itself, copied into pfc.descriptors
};

// Keeps the feature points whose vertex is `kept` (#V flags), in order, their
// entries with them. Returns the number dropped.
int restrict_feature_points(FeaturePoints& points, const std::vector<char>& kept);

// Reads the "features" of a pfc.persistence file made for `mesh`; refuses
// (pfc::Error) another mesh, a feature without an integer "vertex" or with
// one that is not a vertex of the mesh.
FeaturePoints read_feature_points(const std::string& path, const MeshInfo& mesh);

}  // namespace pfc
