#include "dense/pair.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "geometry/curvature.h"
#include "io/envelope.h"

namespace pfc {

namespace {

// The index of the point of `pts` of `type` nearest to `p` (the last of equals), -1 if none
// lies within `radius`.
int nearest_of_type(const std::vector<PairingPoint>& pts, const Mesh::Point& p, FeatureType type, double radius) {
  int best = -1;
  double best_d = radius * radius;
  for (size_t j = 0; j < pts.size(); ++j) {
    if (pts[j].type != type) continue;
    const double d = (pts[j].at - p).sqrnorm();
    if (d <= best_d) best_d = d, best = static_cast<int>(j);
  }
  return best;
}

}  // namespace

std::vector<std::pair<int, int>> mutual_nearest_features(const std::vector<PairingPoint>& a,
                                                         const std::vector<PairingPoint>& b, double radius_a,
                                                         double radius_b) {
  std::vector<std::pair<int, int>> out;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!a[i].open || !a[i].has_image) continue;
    const int j = nearest_of_type(b, a[i].image, a[i].type, radius_b);
    if (j < 0) continue;
    const PairingPoint& y = b[static_cast<size_t>(j)];
    if (!y.open || !y.has_image) continue;
    if (nearest_of_type(a, y.image, y.type, radius_a) == static_cast<int>(i)) out.emplace_back(static_cast<int>(i), j);
  }
  return out;
}

Mesh::Point surface_position(const std::vector<Mesh::Point>& points, const std::vector<Triangle>& triangles,
                             const SurfacePoint& p) {
  const Triangle& t = triangles.at(static_cast<size_t>(p.face));
  return p.bary[0] * points[static_cast<size_t>(t[0])] + p.bary[1] * points[static_cast<size_t>(t[1])] +
         p.bary[2] * points[static_cast<size_t>(t[2])];
}

json to_json(const PairParams& params) { return json{{"radius", params.radius}}; }

PairResult run_pair(const Matches& sigma3, const DenseMap& map, const Mesh& a, const Mesh& b,
                    const PairParams& params, const std::string& map_path) {
  if (!(params.radius > 0) || !std::isfinite(params.radius)) throw Error("pair: --radius must be > 0");
  // The map and the meshes must be those the matches were made on.
  check_mesh(map.a, sigma3.a.mesh, map_path);
  check_mesh(map.b, sigma3.b.mesh, map_path);
  check_mesh(sigma3.a.mesh, mesh_info(a), "mesh a");
  check_mesh(sigma3.b.mesh, mesh_info(b), "mesh b");
  const std::vector<Mesh::Point> pa = mesh_points(a), pb = mesh_points(b);
  const std::vector<Triangle> ta = mesh_triangles(a, "pair"), tb = mesh_triangles(b, "pair");
  std::vector<char> used_a(sigma3.a.features.size(), 0), used_b(sigma3.b.features.size(), 0);
  for (const MatchPair& p : sigma3.pairs) used_a.at(static_cast<size_t>(p.pair.a)) = used_b.at(static_cast<size_t>(p.pair.b)) = 1;
  auto points = [](const FeatureSide& side, const std::vector<char>& used, const std::vector<Mesh::Point>& own,
                   const std::vector<SurfacePoint>& to_other, const std::vector<Mesh::Point>& other,
                   const std::vector<Triangle>& other_tris) {
    std::vector<PairingPoint> out;
    out.reserve(side.features.size());
    for (size_t i = 0; i < side.features.size(); ++i) {
      const Feature& f = side.features[i];
      PairingPoint q;
      q.at = own.at(static_cast<size_t>(f.vertex));
      q.type = f.type;
      const SurfacePoint& sp = to_other.at(static_cast<size_t>(f.vertex));
      q.has_image = has_image(sp);
      if (q.has_image) q.image = surface_position(other, other_tris, sp);
      q.open = !used[i];
      out.push_back(q);
    }
    return out;
  };
  const std::vector<PairingPoint> fa = points(sigma3.a, used_a, pa, map.a_to_b, pb, tb);
  const std::vector<PairingPoint> fb = points(sigma3.b, used_b, pb, map.b_to_a, pa, ta);
  const double sa = std::sqrt(surface_area(a)), sb = std::sqrt(surface_area(b));
  const std::vector<std::pair<int, int>> added = mutual_nearest_features(fa, fb, params.radius * sa, params.radius * sb);
  PairResult out;
  out.matches = sigma3;
  for (const auto& [i, j] : added) {
    const PairingPoint& x = fa[static_cast<size_t>(i)];
    const PairingPoint& y = fb[static_cast<size_t>(j)];
    MatchPair p;
    p.pair = {i, j};
    p.origin = PairOrigin::Dense;
    p.cost = std::max((x.image - y.at).norm() / sb, (y.image - x.at).norm() / sa);
    out.matches.pairs.push_back(p);
  }
  out.n_added = static_cast<int>(added.size());
  out.matches.history["pair"] = to_json(params);
  json& s = out.matches.summary;
  if (!s.is_object()) s = json::object();
  s["n_pairs"] = out.matches.pairs.size();
  s["map_pairs"] = json{{"n_sigma3", sigma3.pairs.size()},
                        {"n_added", out.n_added},
                        {"radius", params.radius},
                        {"map_orientation", map.orientation}};
  return out;
}

}  // namespace pfc
