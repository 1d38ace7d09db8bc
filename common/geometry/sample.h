#pragma once
// Geodesic farthest-point sampling: R reference points spread evenly over a
// surface (the set Y of the paper, section 3.2).
#include <array>
#include <string>
#include <vector>

#include "geometry/components.h"
#include "geometry/geodesic.h"
#include "core/mesh.h"

namespace pfc {

struct SamplingParams {
  int count = 800;  // number of samples R (>= 1); fewer when the mesh has fewer usable vertices
};

// Result of farthest_point_samples.
struct Sampling {
  std::vector<int> samples;       // R vertex ids (0-based), in the order chosen
  std::vector<double> distance;   // #V distances (mesh units) to the nearest sample, by the solver
  double covering_radius = 0;     // largest `distance` over the vertices of sampled components
};

// Deterministic geodesic farthest-point sampling with `solver` on `mesh`.
//
// Start, independent of vertex numbering: for each connected component (of
// the faces; vertices without faces are never sampled), the vertex nearest
// (Euclidean) to its area-weighted centroid is found, and the component's
// first sample is the vertex geodesically farthest from that one. Components
// are taken in decreasing order of area; every component gets its first
// sample before any gets a second (if R < #components, only the R largest
// are sampled). Then each next sample is the vertex farthest from all samples
// so far (ties: lowest id), and the distance field is lowered by
// GeodesicSolver::add_source, never recomputed in full.
// `keep` (#V flags, empty = all): only the components whose vertices are kept
// are sampled (a component is taken whole or not at all, by its lowest vertex).
Sampling farthest_point_samples(const GeodesicSolver& solver, const Mesh& mesh,
                                const SamplingParams& params = {}, const std::vector<char>& keep = {});

// ---- pfc-sample -------------------------------------------------------------
struct SampleParams : SamplingParams {
  GeodesicMethod geodesic = GeodesicParams{}.method;  // distance method
  int proxy_vertices = 50000;  // a mesh of more vertices is sampled on a geodesic proxy of about
                               // this many (geometry/proxy.h); 0 = always on the mesh itself
};

// The samples of a mesh and, when they were taken on a proxy, that proxy
// (the content of a pfc.samples file, io/samples.h).
struct SampleResult {
  std::vector<int> samples;     // R 0-based vertex ids of the mesh, in the order chosen
  double covering_radius = 0;   // mesh units, largest distance to the nearest sample (on the proxy if any)
  bool has_proxy = false;       // sampled on a proxy, given by the next two
  std::vector<int> proxy_vertices;              // #V(proxy) input vertex ids, increasing
  std::vector<std::array<int, 3>> proxy_faces;  // #F(proxy) triples of indices into proxy_vertices
  std::string source;           // the file it was read from, for messages (empty: computed)
  ComponentSummary components;  // what of the mesh was sampled (geometry/components.h)
  bool has_components = false;  // `components` is known (computed, or read from the file)
};

// pfc-sample: farthest_point_samples on the largest component by area of
// `mesh` (restrict_to_largest_component: islands and stray vertices get no
// sample), or on its geodesic proxy when the mesh has more than
// params.proxy_vertices vertices (samples mapped to input ids, the proxy kept
// in the result).
SampleResult run_sample(const Mesh& mesh, const SampleParams& params);

}  // namespace pfc
