#include "eval/repeatability.h"

#include <algorithm>

#include "topology/critical.h"

namespace pfc {

std::vector<PersistentFeature> detect_features(const Mesh& mesh, const CurvatureParams& curvature,
                                               const PersistenceParams& persistence) {
  const std::vector<double> k = compute_curvature(mesh, curvature).gauss;
  const PersistenceResult pers = compute_persistence(process_lower_stars(mesh, k));
  std::vector<std::array<double, 3>> pos;
  pos.reserve(mesh.n_vertices());
  for (auto vh : mesh.vertices()) {
    const auto& p = mesh.point(vh);
    pos.push_back({p[0], p[1], p[2]});
  }
  return select_features(pers, field_scale(k, persistence), persistence, pos);
}

double estimate_diameter(const GeodesicSolver& solver, int sweeps) {
  std::vector<double> d = solver.distances({0});
  auto farthest = [&] {
    int best = 0;
    for (int i = 0; i < static_cast<int>(d.size()); ++i)
      if (d[i] != kUnreachable && (d[best] == kUnreachable || d[i] > d[best])) best = i;
    return best;
  };
  int far = farthest();
  double diameter = 0;
  for (int s = 0; s < sweeps; ++s) {
    d = solver.distances({far});
    far = farthest();
    diameter = std::max(diameter, d[far]);
  }
  return diameter;
}

Repeatability feature_repeatability(const std::vector<PersistentFeature>& f0,
                                    const std::vector<std::vector<double>>& dist,
                                    const std::vector<PersistentFeature>& fk, double radius) {
  Repeatability r;
  r.n_features = static_cast<int>(f0.size());
  for (size_t i = 0; i < f0.size(); ++i)
    for (const auto& g : fk)
      if (g.type == f0[i].type && dist[i][g.vertex] <= radius) {
        ++r.n_found;
        break;
      }
  return r;
}

}  // namespace pfc
