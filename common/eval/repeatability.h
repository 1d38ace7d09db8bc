#pragma once
// How often the feature points of one pose reappear in another pose of the
// same surface (same vertex ids): the fraction of features of pose 0 that have
// a feature of the same type in pose k within `within` x the geodesic
// diameter of pose 0, measured on pose 0.
#include <vector>

#include "geometry/curvature.h"
#include "geometry/geodesic.h"
#include "core/mesh.h"
#include "topology/persistence.h"

namespace pfc {

// The default chain: curvature, ProcessLowerStars, persistence, selection.
std::vector<PersistentFeature> detect_features(const Mesh& mesh, const CurvatureParams& curvature,
                                               const PersistenceParams& persistence);

// Geodesic diameter estimate: farthest-point sweeps from vertex 0 (mesh units).
double estimate_diameter(const GeodesicSolver& solver, int sweeps = 4);

struct Repeatability {
  int n_features = 0;  // features of pose 0
  int n_found = 0;     // of them, with a feature of pose k near
  double fraction() const { return n_features ? double(n_found) / n_features : 0.0; }
};

// `dist`: one #V distance field on pose 0 per feature of `f0`.
Repeatability feature_repeatability(const std::vector<PersistentFeature>& f0,
                                    const std::vector<std::vector<double>>& dist,
                                    const std::vector<PersistentFeature>& fk, double radius);

}  // namespace pfc
