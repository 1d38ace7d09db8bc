#pragma once
// Critical cells of a per-vertex scalar field on a triangle mesh by discrete
// Morse theory: ProcessLowerStars of Robins, Wood & Sheppard (TPAMI 2011) on
// the mesh as a simplicial complex (vertices, edges, triangles).
//
// Order and ties: vertices are ordered by (value, vertex id); the key of a cell
// is the list of its vertices' ranks sorted descending, compared
// lexicographically (a proper prefix is smaller). This total order is a
// filtration (every face precedes its cofaces) refining the lower-star
// filtration; every gradient pair lies in one lower star.
//
//   pfc::CellComplex complex = pfc::build_complex(mesh);
//   pfc::MorseResult morse = pfc::process_lower_stars(complex, field);
//   // morse.critical: minima (dim 0), saddles (dim 1), maxima (dim 2)
#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/mesh.h"
#include "geometry/components.h"

namespace pfc {

// A 2-dimensional simplicial complex with compact arrays. Ids are 0-based.
struct CellComplex {
  int n_vertices = 0;
  std::vector<std::array<int, 2>> edges;           // #E: vertex ids, [0] < [1]
  std::vector<std::array<int, 3>> triangles;       // #F: vertex ids
  std::vector<std::array<int, 3>> triangle_edges;  // #F: edge ids of each triangle
  std::vector<std::array<int, 2>> edge_triangles;  // #E: incident triangle ids, -1 = none
  std::vector<int> vertex_edge_offsets;            // #V+1: CSR offsets into vertex_edges
  std::vector<int> vertex_edges;                   // 2#E: edge ids incident to each vertex
  std::vector<int> vertex_triangle_offsets;        // #V+1: CSR offsets into vertex_triangles
  std::vector<int> vertex_triangles;               // 3#F: triangle ids incident to each vertex

  int n_edges() const { return static_cast<int>(edges.size()); }
  int n_triangles() const { return static_cast<int>(triangles.size()); }
  int euler_characteristic() const { return n_vertices - n_edges() + n_triangles(); }
  bool is_boundary_edge(int e) const { return edge_triangles[e][1] < 0; }
};

// The complex of `mesh` (vertex ids those of the mesh; edge and triangle ids
// are the complex's own). Throws pfc::Error on an edge with more than two
// triangles or a degenerate triangle.
CellComplex build_complex(const Mesh& mesh);
// The complex of a triangle list (vertex ids in [0, n_vertices)); same checks.
CellComplex build_complex(int n_vertices, const std::vector<std::array<int, 3>>& triangles);

// The rank of every vertex in the order by (value, vertex id): #V values, 0 = lowest.
std::vector<int> vertex_ranks(const std::vector<double>& field);

// A critical cell of the discrete gradient.
struct CriticalCell {
  int dim = 0;                          // 0 minimum (vertex), 1 saddle (edge), 2 maximum (triangle)
  int id = -1;                          // vertex, edge or triangle id in the complex
  int vertex = -1;                      // the cell's highest vertex (0-based vertex id)
  std::array<int, 3> cell{{-1, -1, -1}};  // vertex ids by decreasing rank; unused entries -1
  double value = 0.0;                   // field value at `vertex`
  // Saddles only: where the two gradient paths from the edge end, as indices
  // into MorseResult::critical. down: the minima reached from its two
  // endpoints (may be equal); up: the maxima reached through its two sides,
  // -1 = the path leaves through the boundary (or the edge is a boundary edge).
  std::array<int, 2> down{{-1, -1}};
  std::array<int, 2> up{{-1, -1}};
};

// The extent of one connected component of the complex (vertices joined by edges).
struct ComponentExtent {
  int min_vertex = -1;    // lowest vertex in the (value, id) order
  int max_vertex = -1;    // highest vertex in the (value, id) order
  double min_value = 0.0;
  double max_value = 0.0;
  bool closed = true;     // no boundary edge
};

// The discrete gradient and its critical cells.
struct MorseResult {
  std::vector<CriticalCell> critical;  // all critical cells, in increasing key order
  std::vector<int> vertex_edge;        // #V: edge paired with the vertex, -1 = critical
  std::vector<int> edge_vertex;        // #E: vertex paired with the edge, -1 = none
  std::vector<int> edge_triangle;      // #E: triangle paired with the edge, -1 = none
  std::vector<int> triangle_edge;      // #F: edge paired with the triangle, -1 = critical
  std::vector<int> critical_index;     // per cell: index into `critical`, -1 if paired;
                                       // laid out as [vertices | edges | triangles]
  std::vector<int> component;          // #V: component id of each vertex
  std::vector<ComponentExtent> components;  // per component, ordered by lowest vertex id
  int n_minima = 0;
  int n_saddles = 0;
  int n_maxima = 0;
};

// ProcessLowerStars on `complex` with `field` (#V finite values; throws
// pfc::Error otherwise). Also traces the gradient paths of every saddle
// (CriticalCell::down/up) and the components' extents.
MorseResult process_lower_stars(const CellComplex& complex, const std::vector<double>& field);
// Convenience: build_complex(mesh) then the above.
MorseResult process_lower_stars(const Mesh& mesh, const std::vector<double>& field);

// Keeps of morse.critical only the cells whose highest vertex is `kept` (#V
// flags, e.g. ComponentRestriction::kept): the saddles' down/up indices and
// critical_index renumbered, the counts recounted; components, component and
// the gradient arrays unchanged. A gradient path never leaves its component,
// so when `kept` holds whole components every kept saddle's ends are kept
// (throws pfc::Error otherwise). Returns the number of cells dropped.
int restrict_critical_cells(MorseResult& morse, const std::vector<char>& kept);

// ---- pfc.critical files (format major version 1) --------------------------
// Payload keys added to an envelope `doc` (see FORMATS.md):
//   "field": {"name": NAME, "values": [#V numbers]}   the field, for the scale
//   "counts": {"vertices", "edges", "triangles", "euler_characteristic",
//              "minima", "saddles", "maxima"}
//   "components": [{"min_vertex", "min_value", "max_vertex", "max_value", "closed"}]
//   "critical": [{"type": "min"|"saddle"|"max", "dim": 0|1|2, "vertex": V,
//                 "cell": [vertex ids by decreasing (value, id)], "value": x,
//                 "position": [x, y, z], "component": C,
//                 saddles only: "down": [i, j], "up": [i|null, j|null]}]
//     in increasing key order; down/up index this array (0-based), null = the
//     gradient path leaves through the boundary.
void add_critical_payload(nlohmann::json& doc, const CellComplex& complex,
                          const MorseResult& morse, const std::vector<double>& field,
                          const std::string& field_name, const Mesh& mesh);

// What a pfc.critical document holds, read back.
struct CriticalDocument {
  MorseResult morse;  // critical cells (CriticalCell::id = index in the list), components,
                      // component of each critical vertex (others -1); no gradient arrays
  std::string field_name;
  std::vector<double> field;                     // #V values
  std::vector<std::array<double, 3>> positions;  // #V, mesh units; set for critical vertices only
};
// Parses the payload of a pfc.critical document (envelope already checked by
// read_document); throws pfc::Error naming `path` on a missing or bad key.
CriticalDocument critical_from_json(const nlohmann::json& doc, const std::string& path);

// ---- pfc-critical --------------------------------------------------------------
struct CriticalParams {
  std::string field = "gauss_curv";  // the PLY vertex property analysed
};

struct CriticalResult {
  CellComplex complex;
  MorseResult morse;            // critical cells of the kept component only
  ComponentSummary components;  // what was kept (geometry/components.h)
  int n_ignored_cells = 0;      // critical cells on ignored components and stray vertices
};

// pfc-critical: build_complex(mesh), then process_lower_stars with `field` (#V
// values) on the whole mesh, then restrict_critical_cells to its largest
// component by area (restrict_to_largest_component): islands and stray
// vertices give no critical cells, so pfc-persistence finds no feature points there.
CriticalResult run_critical(const Mesh& mesh, const std::vector<double>& field);

}  // namespace pfc
