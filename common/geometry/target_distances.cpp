// Exact source-to-target geodesic distances by limited, growing propagations.
#include "geometry/target_distances.h"

#include <algorithm>
#include <string>

#include "core/error.h"

namespace pfc {

std::vector<double> distances_to_targets(const GeodesicSolver& solver, int source,
                                         const std::vector<int>& targets,
                                         const TargetDistanceParams& params) {
  const int n = solver.n_vertices();
  if (source < 0 || source >= n)
    throw Error("geodesic source " + std::to_string(source) + " out of range [0, " + std::to_string(n) + ")");
  bool all_source = true;
  for (int t : targets) {
    if (t < 0 || t >= n)
      throw Error("geodesic target " + std::to_string(t) + " out of range [0, " + std::to_string(n) + ")");
    all_source = all_source && t == source;
  }
  std::vector<double> out(targets.size(), 0.0);
  if (all_source) return out;  // the source's own distance is 0 in any field
  if (!(params.growth > 1)) throw Error("distances_to_targets: growth must be > 1");
  // add_source(source, dist) lowers `dist` to min(dist, full field) bit for
  // bit, visiting only vertices up to the largest value of `dist`: with dist
  // = L everywhere, a target whose result is below L holds its exact distance.
  thread_local std::vector<double> dist;
  double limit = params.first_limit;
  for (int attempt = 0; attempt < params.max_limited && limit > 0 && limit < kUnreachable; ++attempt) {
    dist.assign(static_cast<size_t>(n), limit);
    solver.add_source(source, dist);
    bool inside = true;
    for (int t : targets) inside = inside && dist[static_cast<size_t>(t)] < limit;
    if (inside) {
      for (size_t k = 0; k < targets.size(); ++k) out[k] = dist[static_cast<size_t>(targets[k])];
      return out;
    }
    limit *= params.growth;
  }
  dist.assign(static_cast<size_t>(n), kUnreachable);
  solver.add_source(source, dist);
  for (size_t k = 0; k < targets.size(); ++k) out[k] = dist[static_cast<size_t>(targets[k])];
  return out;
}

std::vector<double> distances_to_targets(const GeodesicSolver& solver, const Mesh& mesh, int source,
                                         const std::vector<int>& targets, double margin) {
  const int n = static_cast<int>(mesh.n_vertices());
  TargetDistanceParams params;
  if (source >= 0 && source < n) {
    const auto ps = mesh.point(Mesh::VertexHandle(source));
    for (int t : targets)
      if (t >= 0 && t < n)
        params.first_limit = std::max(params.first_limit, margin * (mesh.point(Mesh::VertexHandle(t)) - ps).norm());
  }
  return distances_to_targets(solver, source, targets, params);
}

}  // namespace pfc
