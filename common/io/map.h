#pragma once
// The dense map between two meshes and its file, `pfc.map` (pfc-dense):
// every vertex of A sent to a point of B and every vertex of B to a point of A.
//
//   { envelope (no "mesh" block) ...,
//     "meshes": {"a": MeshInfo, "b": MeshInfo},
//     "orientation": "direct" | "mirrored",
//     "method": {...what the method did: name, parameters, iterations, residual...},
//     "a_to_b": {"vertex": [#V(a) vertex ids of b],
//                "face": [#V(a) face ids of b],
//                "barycentric": [#V(a) x [u, v, w]]},
//     "b_to_a": {...the same with a and b exchanged...},
//     "warnings": [...] (only when there are any: those of the correspondences) }
// A vertex without an image (outside the largest component, when a mesh has
// several or stray vertices) holds vertex -1, face -1, barycentric [0, 0, 0].
//
// FORMATS.md ("pfc.map") describes it with an example.
#include <array>
#include <string>
#include <vector>

#include "io/envelope.h"

namespace pfc {

// The image of one vertex on the target mesh.
struct SurfacePoint {
  // "No image" (a vertex outside the largest component pfc-dense maps): vertex
  // -1, face -1, bary [0, 0, 0] (the default).
  int vertex = -1;  // 0-based id of the target mesh's vertex of the image: a corner of `face` (FORMATS.md)
  int face = -1;    // 0-based index in the target mesh's face list (core/mesh) of the face holding the image
  std::array<double, 3> bary{};  // barycentric coordinates w.r.t. that face's 3 vertices in face-list order (sum 1)
};

// A dense map in both directions.
struct DenseMap {
  MeshInfo a, b;                     // fingerprints (io/envelope.h), like pfc.matches' "meshes" block
  std::string orientation;           // "direct" | "mirrored" (from Σ3)
  std::vector<SurfacePoint> a_to_b;  // #V(a): image on b of vertex i of a
  std::vector<SurfacePoint> b_to_a;  // #V(b): image on a of vertex i of b
  json method = json::object();      // what the method did: name, parameters, per-iteration sizes/energies, final residual
  json warnings = json::array();     // the correspondences' "warnings" (io/matches.h), copied; written when not empty
};

// Whether `p` is an image (false: "no image", vertex -1).
inline bool has_image(const SurfacePoint& p) { return p.vertex >= 0; }

// The pfc.map document of `map` (format version 1.0).
json map_to_json(const DenseMap& map, const Producer& producer);

// Writes a pfc.map file to `path` ("-" = stdout), atomically.
void write_map(const std::string& path, const DenseMap& map, const Producer& producer);

// Reads a pfc.map file (path or "-"). Refuses (pfc::Error, one line naming the
// file) another format or major version, an orientation other than
// direct/mirrored, direction arrays whose length is not the mesh's n_vertices,
// vertex or face ids out of range (0 <= id < n_vertices / n_faces of the
// target) other than the "no image" triple -1, -1, [0, 0, 0], barycentrics
// that are not finite or do not sum to 1 (±1e-6), "warnings" not an array.
DenseMap read_map(const std::string& path);

}  // namespace pfc
