#pragma once
// Geodesic distances from one source to a few target vertices, propagating
// only as far as the farthest target: a propagation limited to a radius L,
// grown by a factor until every target lies inside (then exact), on top of
// GeodesicSolver::add_source. Costs about the area of the disc that reaches
// the farthest target instead of the whole surface.
#include <vector>

#include "geometry/geodesic.h"
#include "core/mesh.h"

namespace pfc {

struct TargetDistanceParams {
  double first_limit = 0;  // mesh units: the first radius L (<= 0: start with a full field)
  double growth = 2;       // L is multiplied by this (> 1) while a target lies beyond it
  int max_limited = 8;     // limited attempts before one full field (which also finds unreachable targets)
};

// Distances (mesh units, one per target, same order) from `source` to
// `targets` (0-based vertex ids), equal bit for bit to
// solver.distances({source})[t]; kUnreachable for a target in another
// component. A target equal to the source is 0 without any propagation.
// Thread-safe (like the solver's queries). Throws pfc::Error on a bad id.
std::vector<double> distances_to_targets(const GeodesicSolver& solver, int source,
                                         const std::vector<int>& targets,
                                         const TargetDistanceParams& params = {});

// The same with the first limit `margin` times the longest straight line
// (mesh units) from the source to a target on `mesh` (a path on the surface is
// never shorter), so that most queries need one limited propagation.
std::vector<double> distances_to_targets(const GeodesicSolver& solver, const Mesh& mesh, int source,
                                         const std::vector<int>& targets, double margin = 1.5);

}  // namespace pfc
