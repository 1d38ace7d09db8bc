#pragma once
// A coarser mesh for geodesic distances on big meshes. Distance fields cost
// time in proportion to the vertex count, but the feature vectors and the
// farthest-point samples need them only to a fraction of a percent; a mesh of
// a few tens of thousands of well-shaped triangles gives that (fast marching
// is ~0.2-0.4 % off the exact distances on the TOSCA meshes at 28k vertices).
//
// The proxy is made by collapsing short edges into one of their end points,
// in passes over all edges with a growing length bound and at most one
// collapse per vertex neighbourhood in a pass, so it needs no priority queue
// and takes a few seconds for millions of vertices. Its vertices are input
// vertices at their exact positions; every input vertex is represented by
// the proxy vertex nearest to it (about a third of a proxy edge away on
// average), so a distance on the proxy is off by that offset at each end
// plus the proxy's own error: ~1 % at a quarter of the surface's diameter.
// Beside OpenMesh's Decimater (quadric or edge-length priority) it is 14-20x
// as fast, as accurate for distances at the stages' sizes and leaves no
// slivers (docs/MEASURED.md).
#include <array>
#include <vector>

#include "core/mesh.h"

namespace pfc {

struct GeodesicProxy {
  Mesh mesh;                    // the coarse mesh
  std::vector<int> kept;        // #V(proxy): input vertex id of proxy vertex i, increasing
  std::vector<int> represent;   // #V(input): the proxy vertex standing for input vertex v
  double target_edge = 0;       // the edge length aimed at (mesh units)
};

// Collapses edges of `mesh` until at most `target_vertices` vertices are
// left (fewer collapses if no legal one remains). A collapse must keep the
// topology (OpenMesh's link condition), keep the boundary where it is (only
// a boundary vertex where the boundary is straight may go, along it), turn
// no face normal by more than 60 degrees, leave no face of a worse shape
// than 0.2 (2 sqrt(3) area / sum of squared sides: 1 equilateral) unless it
// was already, and make no edge longer than twice the target edge length.
// Each input vertex is represented by the proxy vertex nearest to it, found
// by a descent over the proxy from one a few edges away. Deterministic. Throws pfc::Error on target_vertices < 4.
GeodesicProxy make_geodesic_proxy(const Mesh& mesh, int target_vertices);

// The proxy of `mesh` with vertices `kept` (increasing input ids) and
// `faces` (triples of indices into `kept`), as another stage made it (see
// pfc.samples in FORMATS.md), with its representatives and target_edge (the
// edge length of a regular mesh of its size). Throws pfc::Error on ids out of
// range or not increasing, a face that cannot be added (non-manifold), or an
// input vertex connected to no proxy vertex.
GeodesicProxy proxy_from_parts(const Mesh& mesh, std::vector<int> kept,
                               const std::vector<std::array<int, 3>>& faces);

}  // namespace pfc
