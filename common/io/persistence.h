#pragma once
// pfc.persistence files (from pfc-persistence): what the later stages read of
// them. (The payload is written by add_persistence_payload, topology/persistence.h.)
#include <string>
#include <vector>

#include "io/envelope.h"

namespace pfc {

// The feature points X of a pfc.persistence file, as pfc-features reads them.
struct FeaturePoints {
  std::vector<int> vertices;  // |X| 0-based vertex ids, in the file's order
  json entries;               // the "features" array itself, copied into pfc.descriptors
};

// Reads the "features" of a pfc.persistence file made for `mesh`; refuses
// (pfc::Error) another mesh, a feature without an integer "vertex" or with
// one that is not a vertex of the mesh.
FeaturePoints read_feature_points(const std::string& path, const MeshInfo& mesh);

}  // namespace pfc
