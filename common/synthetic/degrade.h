#pragma once
// Synthetic degradations of a mesh for robustness experiments (paper,
// section 4.1): Gaussian noise, outliers, holes, partial models and
// topological noise, three levels each, seeded. Every function returns the
// degraded mesh and the vertex map from its vertices to the input's, so a
// ground truth survives removal and renumbering of vertices.
#include <cstdint>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "io/vertex_map.h"  // format_vertex_map (the map files)

namespace pfc {

enum class DegradeType {
  Noise,     // "noise": Gaussian noise on vertex positions
  Outliers,  // "outliers": a few vertices pushed out along their normal
  Holes,     // "holes": one-ring holes around spread-out vertices, grown per level
  Partial,   // "partial": everything beyond a plane cut away
  Topology   // "topology": handles (tubes) glue parts close in space, far on the surface
};

// "noise", "outliers", ... ; throws pfc::Error on an unknown name.
DegradeType parse_degrade_type(const std::string& name);
std::string to_string(DegradeType type);
std::vector<std::string> degrade_type_names();

struct DegradeParams {
  DegradeType type = DegradeType::Noise;  // which degradation
  int level = 1;                          // strength, 1 | 2 | 3
  std::uint64_t seed = 1;                 // random seed; same seed, same output

  // noise: each coordinate gets N(0, sigma^2), sigma = level * noise_sigma * mean edge length
  // (the paper's "20 / 40 / 60 % of the bounding-ball radius" would leave no shape to match;
  // a multiple of the edge length keeps it recognisable and is resolution-aware).
  double noise_sigma = 0.1;  // fraction of the mean edge length per level
  // outliers: each vertex, with probability outlier_probability, moves along its
  // unit area-weighted outer normal by level * outlier_offset * bounding-box diagonal.
  double outlier_probability = 0.004;  // per vertex, in [0, 1]
  double outlier_offset = 0.01;        // fraction of the bounding-box diagonal per level
  // holes: level 1 removes the faces around hole_count centres (Euclidean
  // farthest-point sampling from a seeded random vertex); each further level
  // removes every face with a vertex on the boundary (the model's own included).
  int hole_count = 20;  // number of hole centres (>= 1)
  // partial: removes the vertices beyond a plane normal to `partial_axis`, at
  // partial_fraction[level - 1] of the bounding-box extent along the axis (of
  // the reference mesh when one is given), measured from the removed side.
  int partial_axis = 0;                                  // 0 = x, 1 = y, 2 = z (TOSCA: x)
  bool partial_remove_high = true;                       // true: remove coordinate > c; false: < c
  std::vector<double> partial_fraction = {0.17, 0.33, 0.50};  // share of the extent, per level
  // topology: level * handles_per_level handles. Each joins a vertex pair
  // closer in space than any other candidate pair whose edge-graph distance
  // exceeds handle_min_graph_distance; it removes one triangle at each end and
  // bridges the two triangular holes with a straight tube of triangles (new
  // vertices in rings about one edge length apart, mapped to -1).
  int handles_per_level = 1;                // handles added per level (>= 1)
  double handle_min_graph_distance = 0.2;   // fraction of the bounding-box diagonal
  double handle_separation = 0.05;          // min distance between ends of different handles,
                                            // fraction of the bounding-box diagonal
  int handle_candidates = 400;              // candidate vertices searched (farthest-point spread)
};

// A degraded mesh and where its vertices came from.
struct Degraded {
  Mesh mesh;
  std::vector<int> vertex_map;  // #V(mesh) 0-based vertex ids of the input mesh (-1: new vertex)
};

// The degradation `params.type` at `params.level`. `reference` (partial only;
// may be null = the mesh itself): a mesh with the same vertex ids (e.g. the
// null pose) on which the cut is decided, then applied to `mesh` by vertex id.
// Throws pfc::Error on bad parameters or a mesh the degradation cannot handle.
Degraded degrade(const Mesh& mesh, const DegradeParams& params, const Mesh* reference = nullptr);

// The single degradations (see DegradeParams); `level` from params.
Degraded add_noise(const Mesh& mesh, const DegradeParams& params);
Degraded add_outliers(const Mesh& mesh, const DegradeParams& params);
Degraded make_holes(const Mesh& mesh, const DegradeParams& params);
Degraded cut_partial(const Mesh& mesh, const DegradeParams& params, const Mesh* reference = nullptr);
Degraded add_handles(const Mesh& mesh, const DegradeParams& params);

// Euler characteristic V - E + F of `mesh` (isolated vertices count).
int euler_characteristic(const Mesh& mesh);

// pfc-degrade's entry point: degrade (the scheme of core/stage.h).
Degraded run_degrade(const Mesh& mesh, const DegradeParams& params, const Mesh* reference = nullptr);
// pfc-degrade's log: "V -> V' vertices, F -> F' faces, Euler characteristic X -> X'".
std::string degrade_summary(const Mesh& before, const Mesh& after);

}  // namespace pfc
