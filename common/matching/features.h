#pragma once
// Feature vectors of the paper's section 3.2: for a feature point x and the
// reference points Y, f(x, y) = 1 / (1 + g(x, y) / s) over y in Y, sorted
// non-decreasing, with s = sqrt(surface area) making them scale-free; and the
// geodesic distances between the feature points, which the later stages need.
#include <string>
#include <vector>

#include "geometry/components.h"
#include "geometry/geodesic.h"
#include "core/mesh.h"
#include "geometry/sample.h"

namespace pfc {

struct DescriptorParams {
  int threads = 0;     // worker threads for the |X| distance fields; 0 = all cores
  int observers = 256;  // observers: the first this many samples (all if fewer), see below
  double scale = 0;     // s, mesh units; 0 = descriptor_scale(mesh) (give the full mesh's when
                        // `mesh` is a geodesic proxy of it, see geometry/proxy.h)
};

// (Named apart from pfc::Descriptors of io/matches.h, the reader of pfc.descriptors files.)
struct DescriptorResult {
  double scale = 0;  // s = sqrt(total surface area), mesh units
  // |X| rows of R values in (0, 1], non-decreasing; 0 for a sample another
  // component holds (g = kUnreachable).
  std::vector<std::vector<double>> vectors;
  // |X| x |X| geodesic distances between feature points, mesh units,
  // symmetrised: (g(x_i, x_j) + g(x_j, x_i)) / 2, zero diagonal;
  // kUnreachable between components.
  std::vector<std::vector<double>> geodesics;
  // |X| x |X| radians in (-pi, pi]: bearings[i][j] is the direction at x_i in
  // which the geodesic to x_j leaves (minus the gradient of the distance from
  // x_j), as an angle in a tangent frame at x_i whose normal is the outward
  // surface normal. Only differences bearings[i][j] - bearings[i][k] mean
  // something: they are intrinsic, and change sign under a mirror map.
  // kUnreachable where undefined (i = j, x_j next to x_i, unreachable).
  std::vector<std::vector<double>> bearings;
  // Observers: the first m = min(params.observers, R) samples (farthest-point
  // order, so they cover the surface evenly), points from which the feature
  // points are seen. |X| rows of m entries each:
  // observer_distances[i][k] = g(x_i, y_k), mesh units (kUnreachable between
  // components); observer_bearings[i][k] = the direction at y_k in which the
  // geodesic to x_i leaves, in a frame at y_k with the outward normal, as for
  // `bearings` (kUnreachable where undefined: y_k next to x_i, unreachable).
  // Unlike bearings at the feature points (often limb tips, where every
  // geodesic leaves the same way), observers on the torso see the limbs in
  // well separated directions.
  std::vector<std::vector<double>> observer_distances;
  std::vector<std::vector<double>> observer_bearings;
};

// s = sqrt(sum of face areas), mesh units.
double descriptor_scale(const Mesh& mesh);

// One distance field per feature point (0-based vertex ids `features`), run on
// `params.threads` std::threads with a fixed assignment of rows to threads,
// so the result does not depend on the thread count. `samples` are the R
// reference vertex ids. Throws pfc::Error on an out-of-range id.
DescriptorResult compute_descriptors(const GeodesicSolver& solver, const Mesh& mesh,
                                const std::vector<int>& features, const std::vector<int>& samples,
                                const DescriptorParams& params = {});

// ---- pfc-features -----------------------------------------------------------
struct FeaturesParams : DescriptorParams {
  GeodesicMethod geodesic = GeodesicParams{}.method;  // distance method
  int proxy_vertices = 50000;  // on a mesh of more vertices, the distance fields run on a geodesic
                               // proxy of about this many (geometry/proxy.h); 0 = always the mesh
};

struct FeaturesResult {
  DescriptorResult descriptors;  // s of the mesh's kept component, distances on the proxy if one was used
  // The mesh restricted to its largest component by area (geometry/components.h):
  std::vector<int> feature_index;  // |X|: index into the input features of each row, increasing
  std::vector<int> samples;        // R: the input samples on the kept component, in order
  ComponentSummary components;     // what was kept
  int n_ignored_features = 0;      // input features elsewhere (islands, stray vertices), left out
  int n_ignored_samples = 0;       // input samples elsewhere, left out
  int proxy_n_vertices = 0;      // the proxy's size (0 = none used)
  int proxy_n_faces = 0;
  std::string proxy_from;        // "samples" (the one pfc-sample recorded) | "built" | "" (none)
};

// pfc-features: compute_descriptors of `features` (0-based vertex ids) over
// `samples.samples`, both restricted to the largest component of `mesh` by
// area (feature points and samples elsewhere are left out, and s is the square
// root of that component's area), on the mesh or, on a mesh of more than
// params.proxy_vertices vertices, on the proxy `samples` records (else one
// built here), each point represented by its proxy vertex. Throws pfc::Error
// (naming samples.source) on a recorded proxy that does not fit `mesh`, and
// when no sample is left on the kept component.
FeaturesResult run_features(const Mesh& mesh, const std::vector<int>& features,
                            const SampleResult& samples, const FeaturesParams& params);

}  // namespace pfc
