#pragma once
// The "mesh_components" record of the per-mesh files (pfc.critical,
// pfc.persistence, pfc.samples, pfc.descriptors; FORMATS.md): what of a mesh
// the stage used (geometry/components.h).
//   "mesh_components": {"n": 31, "kept": 1, "kept_lowest_vertex": 0,
//                       "n_vertices": 41962, "n_vertices_kept": 40962,
//                       "n_stray_vertices": 1000, "area_kept": 25.1,
//                       "area_share_kept": 0.987, "largest_ignored_ratio": 0.0041,
//                       "rule": "largest_by_area"}
#include <optional>
#include <string>

#include "geometry/components.h"
#include "io/envelope.h"

namespace pfc {

json to_json(const ComponentSummary& summary);

// The record of `doc` ("mesh_components"), or nothing when the file has none
// (written before the record existed). Throws pfc::Error naming `path` on a
// malformed record.
std::optional<ComponentSummary> components_from_document(const json& doc, const std::string& path);

}  // namespace pfc
