#pragma once
// The connected components of a mesh's faces, their areas, and the part of a
// messy mesh (a scan: a body plus islands of debris, vertices no face uses)
// that pfc matches.
//
// The rule (a metric one, no vertex counts): the stages that choose points
// (pfc-critical / pfc-persistence: the feature points X; pfc-sample: the
// samples Y; pfc-features) use only the vertices of the largest component by
// surface area. Every other component (an island) and every vertex without a
// face (a stray vertex) is ignored; vertex ids stay those of the input file
// (nothing is renumbered, the ignored vertices are simply never chosen).
// Geodesics never cross between components, so matching two bodies at once
// cannot work; when an ignored component is large (its area at least
// kLargeComponentRatio of the kept one's: not debris but a part of the body,
// or another body) the result says it may not be trusted (pfc-assign's
// "warnings", matching/assign.h).
#include <string>
#include <vector>

#include "core/mesh.h"

namespace pfc {

// An ignored component of at least this fraction of the kept component's area
// makes the match untrusted (a fraction of an area, dimensionless): scan
// debris is far below it (islands of a few faces), a detached limb or a
// second body above it.
constexpr double kLargeComponentRatio = 0.1;

// The components of the face graph (two faces sharing a vertex are connected).
struct MeshComponents {
  // #V: the component of each vertex, 0-based, 0 = the largest by area;
  // -1 = a stray vertex (no face uses it).
  std::vector<int> component;
  // Per component, in decreasing order of area (ties: lowest vertex id first):
  std::vector<double> area;        // mesh units^2 (sum of its face areas, in face order)
  std::vector<int> lowest_vertex;  // its lowest vertex id (0-based)
  std::vector<int> n_vertices;     // its vertex count
  std::vector<int> n_faces;        // its face count
  int n_stray_vertices = 0;        // vertices without a face
  double total_area = 0;           // mesh units^2, all faces (in face order)

  int n_components() const { return static_cast<int>(area.size()); }
};

MeshComponents mesh_components(const Mesh& mesh);

// What the point-choosing stages keep of a mesh, and the numbers their
// outputs record ("mesh_components", FORMATS.md).
struct ComponentSummary {
  int n_components = 0;          // components of the face graph
  int n_kept = 0;                // components used: 1 (the largest), 0 for a mesh without faces
  int kept_lowest_vertex = -1;   // the kept component's lowest vertex id (-1: none)
  int n_vertices = 0;            // #V of the mesh
  int n_vertices_kept = 0;       // vertices of the kept component
  int n_stray_vertices = 0;      // vertices without a face (ignored)
  double area_kept = 0;          // mesh units^2
  double area_share_kept = 1;    // area_kept / total area (1 for a mesh without faces)
  // The largest ignored component's area / the kept one's (0: none ignored):
  // near 0 for debris, near 1 when the mesh holds two bodies of one size.
  double largest_ignored_ratio = 0;
  bool restricts() const { return n_components > n_kept || n_stray_vertices > 0; }
};

// The restriction of a mesh to its largest component by area.
struct ComponentRestriction {
  MeshComponents components;
  std::vector<char> kept;  // #V: 1 = a vertex of the kept (largest) component
  ComponentSummary summary;
};

ComponentRestriction restrict_to_largest_component(const Mesh& mesh);

// The sum of the areas of the faces whose vertices are all `kept` (#V flags),
// in face order (equal, bit for bit, to the sum over all faces when all are kept).
double kept_area(const Mesh& mesh, const std::vector<char>& kept);

// One line for people, e.g. "the mesh has 31 components and 1000 vertices without faces:
// using the largest component (40962 vertices, 98.7 % of the area), ignoring
// 30 components (1.3 % of the area, the largest 0.41 % of the kept one) and
// the 1000 stray vertices". Empty when nothing is ignored.
std::string component_summary_line(const ComponentSummary& summary);

}  // namespace pfc
