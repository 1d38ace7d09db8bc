#pragma once
// Resolution series of a mesh that keep a vertex-id ground truth: Loop
// subdivision (finer; original vertices keep their ids, new vertices are
// numbered from the connectivity alone, so two poses with one face list stay
// in identity correspondence), quadric decimation (coarser; with the vertex
// map to the input) and transfer of a decimated connectivity to another pose.
#include <cstdint>
#include <string>
#include <vector>

#include "core/mesh.h"

namespace pfc {

struct LoopParams {
  int levels = 1;                      // subdivision levels (>= 0); each multiplies #F by 4
  std::int64_t max_vertices = 100000000;  // refuse a result with more vertices (about 80 bytes each)
};

// Loop subdivision, `params.levels` times. Per level: vertex v < #V keeps its
// id and moves by the even rule (interior, valence n: (1 - n b) v + b sum of
// neighbours, b = (5/8 - (3/8 + cos(2 pi / n) / 4)^2) / n; on the boundary:
// 3/4 v + 1/8 (its two boundary neighbours); a vertex with more than two
// boundary edges or none at all stays put); edge e gets vertex #V + e, where
// edges are numbered in order of first appearance walking faces 0..#F-1 and
// their sides (v0 v1), (v1 v2), (v2 v0) -- an order of the face list only,
// never of positions -- at 3/8 (a + b) + 1/8 (c + d) (interior) or (a + b) / 2
// (boundary edge, a crease). Face f (v0 v1 v2) with edge vertices m01 m12 m20
// becomes faces 4f..4f+3 = (v0 m01 m20), (v1 m12 m01), (v2 m20 m12), (m01 m12 m20).
// Per level V' = V + E, E' = 2E + 3F, F' = 4F; the Euler characteristic is kept.
// Linear time. Throws pfc::Error on negative levels, a result above
// params.max_vertices, or an edge with more than two faces.
Mesh loop_subdivide(const Mesh& mesh, const LoopParams& params);

// A map between vertices of `mesh` (e.g. its left/right symmetry; line i =
// image of vertex i or -1) carried through `levels` Loop levels: original
// vertices keep their image, the vertex of edge (a, b) maps to the vertex of
// edge (map a, map b), or -1 where that is not an edge. Same numbering as
// loop_subdivide. Throws pfc::Error on a map of the wrong size or range.
std::vector<int> loop_subdivide_map(const Mesh& mesh, const std::vector<int>& map, int levels);

// The same map restricted to the vertices `kept` (ids of `mesh`, e.g. a
// decimation's vertex map): entry i is the new id of the image of kept[i],
// or, when that image was not kept, of the kept vertex nearest to it (ties:
// the lower new id); -1 stays -1.
std::vector<int> restrict_map_nearest(const Mesh& mesh, const std::vector<int>& map, const std::vector<int>& kept);

// Vertex count after `levels` Loop levels (V + E, repeated), without subdividing.
std::int64_t loop_vertex_count(const Mesh& mesh, int levels);

struct DecimateParams {
  int target_vertices = 5000;  // vertices wanted in the result (>= 4)
};

// A decimated mesh and where its vertices came from.
struct Decimated {
  Mesh mesh;
  std::vector<int> vertex_map;  // #V(mesh) 0-based vertex ids of the input, increasing
};

// Quadric-error decimation (OpenMesh Decimater, ModQuadric + ModNormalFlipping)
// by halfedge collapses down to params.target_vertices vertices, or fewer
// collapses if no legal one is left (the count is then above the target).
// Collapses keep the topology (link condition), so the Euler characteristic is
// kept; surviving vertices keep their exact positions and are renumbered in
// their input order, faces in the order OpenMesh leaves them. Isolated input
// vertices are dropped. Throws pfc::Error on a target < 4 or a mesh without faces.
Decimated decimate(const Mesh& mesh, const DecimateParams& params);

// The connectivity of `like` (e.g. pose 0 decimated) on another pose: vertex
// i at pose.point(map[i]), faces those of `like` in its order. `map`: #V(like)
// 0-based ids of `pose`. Throws pfc::Error if the map does not have one entry
// per vertex of `like` or an entry is outside [0, #V(pose)).
Mesh transfer_connectivity(const Mesh& like, const std::vector<int>& map, const Mesh& pose);

// ---- pfc-remesh: one entry point per subcommand ------------------------------
// "V vertices, F faces, Euler characteristic X", for the logs.
std::string mesh_counts(const Mesh& mesh);

struct RemeshResult {
  Mesh mesh;
  std::vector<int> vertex_map;  // decimate: #V(mesh) input ids (decimate's map); else empty
  std::vector<int> sym;         // the symmetric map carried to `mesh` (empty if none was given)
};

// pfc-remesh loop: loop_subdivide, and `sym` (a map of `mesh` to itself, or
// empty) through loop_subdivide_map.
RemeshResult run_remesh_loop(const Mesh& mesh, const LoopParams& params, const std::vector<int>& sym);
// pfc-remesh decimate: decimate, and `sym` (or empty) by restrict_map_nearest.
RemeshResult run_remesh_decimate(const Mesh& mesh, const DecimateParams& params, const std::vector<int>& sym);
// pfc-remesh transfer: transfer_connectivity; refuses (pfc::Error naming
// `map_path` and `like_path`) a -1 entry of `map`.
Mesh run_remesh_transfer(const Mesh& like, const std::vector<int>& map, const Mesh& pose,
                         const std::string& map_path, const std::string& like_path);

}  // namespace pfc
