#include "dense/pair.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <string>

#include "core/error.h"
#include "core/parallel.h"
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

// Compressed lists per vertex: first[v] .. first[v + 1] index `items`. (dense.cpp
// keeps a list per vertex for its coarse meshes; here the meshes are the
// full ones, and at 1.78M vertices compressed lists make pfc-pair 8.8 s
// instead of 11.0 s: docs/BENCHMARK.md.)
struct Lists {
  std::vector<int> first, items;
};

// The faces around each vertex, or (neighbours) the vertices joined to it by
// an edge, each once.
Lists around(int n_vertices, const std::vector<Triangle>& tris, bool neighbours) {
  Lists l;
  l.first.assign(static_cast<size_t>(n_vertices) + 1, 0);
  const int per = neighbours ? 2 : 1;
  for (const Triangle& t : tris)
    for (int v : t) l.first[static_cast<size_t>(v) + 1] += per;
  for (size_t v = 0; v < static_cast<size_t>(n_vertices); ++v) l.first[v + 1] += l.first[v];
  l.items.resize(static_cast<size_t>(l.first.back()));
  std::vector<int> at(l.first.begin(), l.first.end() - 1);
  for (size_t f = 0; f < tris.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const size_t v = static_cast<size_t>(tris[f][static_cast<size_t>(k)]);
      if (neighbours) {
        l.items[static_cast<size_t>(at[v]++)] = tris[f][static_cast<size_t>((k + 1) % 3)];
        l.items[static_cast<size_t>(at[v]++)] = tris[f][static_cast<size_t>((k + 2) % 3)];
      } else {
        l.items[static_cast<size_t>(at[v]++)] = static_cast<int>(f);
      }
    }
  if (!neighbours) return l;
  // Each neighbour once (it came once per face shared with v).
  std::vector<int> first(l.first.size(), 0);
  size_t end = 0;
  for (size_t v = 0; v < static_cast<size_t>(n_vertices); ++v) {
    const auto b = l.items.begin() + l.first[v], e = l.items.begin() + l.first[v + 1];
    std::sort(b, e);
    const auto u = std::unique(b, e);
    first[v] = static_cast<int>(end);
    for (auto it = b; it != u; ++it) l.items[end++] = *it;
  }
  first[static_cast<size_t>(n_vertices)] = static_cast<int>(end);
  l.items.resize(end);
  l.first.swap(first);
  return l;
}

// The signed area of face f's image (direct_share in pair.h), `sign` the
// product of both meshes' enclosed-volume signs; 0 when a corner has no image.
double image_turn(const std::vector<Triangle>& own_tris, const std::vector<SurfacePoint>& to_other,
                  const std::vector<Mesh::Point>& other, const std::vector<Triangle>& other_tris, double sign,
                  size_t f) {
  const Triangle& t = own_tris[f];
  Mesh::Point img[3], ref(0, 0, 0);
  for (size_t k = 0; k < 3; ++k) {
    const SurfacePoint& sp = to_other[static_cast<size_t>(t[k])];
    if (!has_image(sp)) return 0;
    img[k] = surface_position(other, other_tris, sp);
    const Triangle& ft = other_tris.at(static_cast<size_t>(sp.face));
    const Mesh::Point& q0 = other[static_cast<size_t>(ft[0])];
    ref += OpenMesh::cross(other[static_cast<size_t>(ft[1])] - q0, other[static_cast<size_t>(ft[2])] - q0);
  }
  const double r = ref.norm();
  if (!(r > 0)) return 0;
  return 0.5 * OpenMesh::dot(OpenMesh::cross(img[1] - img[0], img[2] - img[0]), ref) / r * sign;
}

}  // namespace

double direct_share(const std::vector<Mesh::Point>& own, const std::vector<Triangle>& own_tris,
                    const std::vector<SurfacePoint>& to_other, const std::vector<Mesh::Point>& other,
                    const std::vector<Triangle>& other_tris) {
  if (to_other.size() != own.size()) throw Error("orientation: the map does not cover the mesh");
  const double sign = enclosed_volume_sign(own, own_tris) * enclosed_volume_sign(other, other_tris);
  double direct = 0, total = 0;
  for (size_t f = 0; f < own_tris.size(); ++f) {
    const double v = image_turn(own_tris, to_other, other, other_tris, sign, f);
    total += std::abs(v);
    if (v > 0) direct += v;
  }
  return total > 0 ? direct / total : 0.5;
}

double enclosed_volume_sign(const std::vector<Mesh::Point>& points, const std::vector<Triangle>& triangles) {
  double v = 0;
  for (const Triangle& t : triangles)
    v += OpenMesh::dot(points[static_cast<size_t>(t[0])],
                       OpenMesh::cross(points[static_cast<size_t>(t[1])], points[static_cast<size_t>(t[2])]));
  return v >= 0 ? 1 : -1;
}

std::vector<double> local_direct_share(const std::vector<Mesh::Point>& own, const std::vector<Triangle>& own_tris,
                                       const std::vector<SurfacePoint>& to_other,
                                       const std::vector<Mesh::Point>& other,
                                       const std::vector<Triangle>& other_tris, const std::vector<int>& centres,
                                       double radius) {
  const int n = static_cast<int>(own.size());
  if (to_other.size() != own.size()) throw Error("orientation: the map does not cover the mesh");
  for (int c : centres)
    if (c < 0 || c >= n) throw Error("orientation: vertex " + std::to_string(c) + " out of range");
  std::vector<double> out(centres.size(), 0.5);
  if (centres.empty()) return out;
  const double sign = enclosed_volume_sign(own, own_tris) * enclosed_volume_sign(other, other_tris);
  const Lists nb = around(n, own_tris, true), vf = around(n, own_tris, false);
  const int threads = worker_threads(0, centres.size());
  // Per face its image's signed area (image_turn).
  std::vector<double> turn(own_tris.size());
  run_threads(threads, [&](int t) {
    for (size_t f = static_cast<size_t>(t); f < own_tris.size(); f += static_cast<size_t>(threads))
      turn[f] = image_turn(own_tris, to_other, other, other_tris, sign, f);
  });
  // Shortest paths along edges from each centre, up to `radius`; a face counts
  // when all its corners are reached. Centre c on thread c mod threads, each
  // thread with its own distances.
  struct Scratch {
    std::vector<double> dist;
    std::vector<int> reached;
  };
  std::vector<Scratch> scratch(static_cast<size_t>(threads));
  for (Scratch& sc : scratch) sc.dist.assign(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  parallel_strided(centres.size(), threads, [&](size_t c) {
    Scratch& sc = scratch[c % static_cast<size_t>(threads)];
    std::vector<double>& dist = sc.dist;
    std::vector<int>& reached = sc.reached;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
    dist[static_cast<size_t>(centres[c])] = 0;
    heap.emplace(0.0, centres[c]);
    reached.clear();
    while (!heap.empty()) {
      const auto [d, u] = heap.top();
      heap.pop();
      if (d > dist[static_cast<size_t>(u)]) continue;
      reached.push_back(u);
      for (int k = nb.first[static_cast<size_t>(u)]; k < nb.first[static_cast<size_t>(u) + 1]; ++k) {
        const int w = nb.items[static_cast<size_t>(k)];
        const double dw = d + (own[static_cast<size_t>(w)] - own[static_cast<size_t>(u)]).norm();
        if (dw <= radius && dw < dist[static_cast<size_t>(w)]) {
          dist[static_cast<size_t>(w)] = dw;
          heap.emplace(dw, w);
        }
      }
    }
    double direct = 0, total = 0;
    for (int u : reached)
      for (int k = vf.first[static_cast<size_t>(u)]; k < vf.first[static_cast<size_t>(u) + 1]; ++k) {
        const int f = vf.items[static_cast<size_t>(k)];
        const Triangle& t = own_tris[static_cast<size_t>(f)];
        // Each face once: from its corner of the smallest id, all corners reached.
        if (u != std::min({t[0], t[1], t[2]})) continue;
        if (!(dist[static_cast<size_t>(t[0])] <= radius && dist[static_cast<size_t>(t[1])] <= radius &&
              dist[static_cast<size_t>(t[2])] <= radius))
          continue;
        const double v = turn[static_cast<size_t>(f)];
        total += std::abs(v);
        if (v > 0) direct += v;
      }
    if (total > 0) out[c] = direct / total;
    for (int u : reached) dist[static_cast<size_t>(u)] = std::numeric_limits<double>::infinity();
  });
  return out;
}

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

json to_json(const PairParams& params) {
  return json{{"radius", params.radius}, {"orientation_radius", params.orientation_radius}, {"replace", params.replace}};
}

namespace {

// The map's record of the Σ3 pairs it was made without (pfc-dense's
// method.contradicted_pairs when "dropped"), checked against Σ3: each names a pair
// of Σ3 by its index and its two features.
json dropped_by_map(const Matches& sigma3, const DenseMap& map, const std::string& map_path) {
  const json none = json::array();
  if (!map.method.is_object() || !map.method.contains("contradicted_pairs")) return none;
  const json& rec = map.method["contradicted_pairs"];
  const std::string bad = map_path + ": method.contradicted_pairs does not name pairs of these matches";
  if (!rec.is_object() || !rec.contains("dropped") || !rec["dropped"].is_boolean() || !rec.contains("pairs") ||
      !rec["pairs"].is_array())
    throw Error(bad);
  if (!rec["dropped"].get<bool>()) return none;
  std::vector<char> seen(sigma3.pairs.size(), 0);
  for (const json& t : rec["pairs"]) {
    if (!t.is_object() || !t.contains("pair") || !t["pair"].is_number_integer() || t["pair"].get<long long>() < 0 ||
        !t.contains("a") || !t["a"].is_number_integer() || !t.contains("b") || !t["b"].is_number_integer())
      throw Error(bad);
    const size_t k = static_cast<size_t>(t["pair"].get<long long>());
    if (k >= sigma3.pairs.size() || seen[k] || sigma3.pairs[k].pair.a != t["a"].get<int>() ||
        sigma3.pairs[k].pair.b != t["b"].get<int>())
      throw Error(bad);
    seen[k] = 1;
  }
  return rec["pairs"];
}

}  // namespace

PairResult run_pair(const Matches& sigma3, const DenseMap& map, const Mesh& a, const Mesh& b,
                    const PairParams& params, const std::string& map_path) {
  if (!(params.radius > 0) || !std::isfinite(params.radius)) throw Error("pair: --radius must be > 0");
  if (!(params.orientation_radius >= 0) || !std::isfinite(params.orientation_radius))
    throw Error("pair: --orientation-radius must be >= 0");
  // The map and the meshes must be those the matches were made on.
  check_mesh(map.a, sigma3.a.mesh, map_path);
  check_mesh(map.b, sigma3.b.mesh, map_path);
  check_mesh(sigma3.a.mesh, mesh_info(a), "mesh a");
  check_mesh(sigma3.b.mesh, mesh_info(b), "mesh b");
  const std::vector<Mesh::Point> pa = mesh_points(a), pb = mesh_points(b);
  const std::vector<Triangle> ta = mesh_triangles(a, "pair"), tb = mesh_triangles(b, "pair");
  // The Σ3 pairs the map was made without (pfc-dense's contradicted_pairs): out of
  // the result, their features open like any unmatched one.
  const json dropped = dropped_by_map(sigma3, map, map_path);
  std::vector<char> drop(sigma3.pairs.size(), 0);
  for (const json& t : dropped) drop[static_cast<size_t>(t["pair"].get<long long>())] = 1;
  std::vector<MatchPair> kept;  // Σ3's pairs less the dropped ones
  for (size_t k = 0; k < sigma3.pairs.size(); ++k)
    if (!drop[k]) kept.push_back(sigma3.pairs[k]);
  std::vector<char> used_a(sigma3.a.features.size(), 0), used_b(sigma3.b.features.size(), 0);
  for (const MatchPair& p : kept) used_a.at(static_cast<size_t>(p.pair.a)) = used_b.at(static_cast<size_t>(p.pair.b)) = 1;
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
  std::vector<PairingPoint> fa = points(sigma3.a, used_a, pa, map.a_to_b, pb, tb);
  std::vector<PairingPoint> fb = points(sigma3.b, used_b, pb, map.b_to_a, pa, ta);
  const double sa = std::sqrt(surface_area(a)), sb = std::sqrt(surface_area(b));
  const double ra = params.radius * sa, rb = params.radius * sb;
  // The pairs the map makes of all features, paired or not (each feature in
  // at most one: each is the other's nearest).
  std::vector<std::pair<int, int>> all_mutual;
  {
    std::vector<PairingPoint> oa = fa, ob = fb;
    for (PairingPoint& q : oa) q.open = true;
    for (PairingPoint& q : ob) q.open = true;
    all_mutual = mutual_nearest_features(oa, ob, ra, rb);
  }
  // Each feature's pair among them (index into all_mutual), -1 if none.
  std::vector<int> mutual_of_a(fa.size(), -1), mutual_of_b(fb.size(), -1);
  for (size_t m = 0; m < all_mutual.size(); ++m)
    mutual_of_a[static_cast<size_t>(all_mutual[m].first)] = mutual_of_b[static_cast<size_t>(all_mutual[m].second)] =
        static_cast<int>(m);
  // A map pair's cost: the larger of its two distances to the other's image, / sqrt(area).
  auto pair_cost = [&](int i, int j) {
    return std::max((fa[static_cast<size_t>(i)].image - fb[static_cast<size_t>(j)].at).norm() / sb,
                    (fb[static_cast<size_t>(j)].image - fa[static_cast<size_t>(i)].at).norm() / sa);
  };
  // A kept Σ3 pair the map does not confirm (neither point is the other's
  // nearest feature through the map, within the radius) while it pairs one of
  // its points with an open feature: that map pair replaces it, and the
  // other point is open (docs/DESIGN.md, "Σ3's pairs the map places better").
  // Candidates here; they face the orientation check with the added pairs.
  struct Replacement {
    size_t kept_index;  // into kept
    size_t mutual;      // into all_mutual
  };
  std::vector<Replacement> candidates;
  if (params.replace) {
    for (size_t k = 0; k < kept.size(); ++k) {
      const int x = kept[k].pair.a, y = kept[k].pair.b;
      const PairingPoint& px = fa[static_cast<size_t>(x)];
      const PairingPoint& py = fb[static_cast<size_t>(y)];
      const bool confirmed = (px.has_image && nearest_of_type(fb, px.image, px.type, rb) == y) ||
                             (py.has_image && nearest_of_type(fa, py.image, py.type, ra) == x);
      if (confirmed) continue;
      // The map pair through x (to an open y') or through y (from an open x'),
      // the nearer one if both.
      int best = -1;
      double best_cost = std::numeric_limits<double>::infinity();
      for (int m : {mutual_of_a[static_cast<size_t>(x)], mutual_of_b[static_cast<size_t>(y)]}) {
        if (m < 0) continue;
        const auto [i, j] = all_mutual[static_cast<size_t>(m)];
        if ((i != x && !fa[static_cast<size_t>(i)].open) || (j != y && !fb[static_cast<size_t>(j)].open)) continue;
        const double cost = pair_cost(i, j);
        if (cost < best_cost) best_cost = cost, best = m;
      }
      if (best >= 0) candidates.push_back({k, static_cast<size_t>(best)});
    }
  }
  PairResult out;
  out.matches = sigma3;
  out.n_dropped = static_cast<int>(dropped.size());
  // Where the map turns against its own orientation it mirrors a region (a
  // leg sent to the other side's leg, turned over): pairs read off it there
  // are mirrored too. Checked at the map's pairs that can replace a Σ3 pair
  // or be added (each feature open, or in a Σ3 pair that may be replaced)
  // and, for the record, at Σ3's.
  const size_t nm = all_mutual.size();
  std::vector<double> share_a(nm + kept.size(), 0.5), share_b(nm + kept.size(), 0.5);
  const bool direct = map.orientation != "mirrored";
  if (params.orientation_radius > 0) {
    std::vector<char> free_a(fa.size(), 0), free_b(fb.size(), 0);
    for (size_t i = 0; i < fa.size(); ++i) free_a[i] = fa[i].open;
    for (size_t j = 0; j < fb.size(); ++j) free_b[j] = fb[j].open;
    for (const Replacement& r : candidates)
      free_a[static_cast<size_t>(kept[r.kept_index].pair.a)] = free_b[static_cast<size_t>(kept[r.kept_index].pair.b)] = 1;
    std::vector<int> ca, cb;
    std::vector<size_t> at;  // the share's index of each centre
    for (size_t m = 0; m < nm; ++m) {
      const auto [i, j] = all_mutual[m];
      if (!free_a[static_cast<size_t>(i)] || !free_b[static_cast<size_t>(j)]) continue;
      ca.push_back(sigma3.a.features[static_cast<size_t>(i)].vertex);
      cb.push_back(sigma3.b.features[static_cast<size_t>(j)].vertex);
      at.push_back(m);
    }
    for (size_t k = 0; k < kept.size(); ++k) {
      ca.push_back(sigma3.a.features[static_cast<size_t>(kept[k].pair.a)].vertex);
      cb.push_back(sigma3.b.features[static_cast<size_t>(kept[k].pair.b)].vertex);
      at.push_back(nm + k);
    }
    const std::vector<double> la = local_direct_share(pa, ta, map.a_to_b, pb, tb, ca, params.orientation_radius * sa);
    const std::vector<double> lb = local_direct_share(pb, tb, map.b_to_a, pa, ta, cb, params.orientation_radius * sb);
    for (size_t c = 0; c < at.size(); ++c) share_a[at[c]] = la[c], share_b[at[c]] = lb[c];
  }
  auto turned = [&](size_t k) {
    return params.orientation_radius > 0 && (turns_against(share_a[k], direct) || turns_against(share_b[k], direct));
  };
  json sigma3_reversed = json::array();
  for (size_t k = 0; k < kept.size(); ++k)
    if (turned(nm + k)) {
      ++out.n_sigma3_reversed;
      sigma3_reversed.push_back(json{{"a", kept[k].pair.a}, {"b", kept[k].pair.b},
                                     {"direct_share_a", share_a[nm + k]}, {"direct_share_b", share_b[nm + k]}});
    }
  // A map that disagrees with Σ3 as a whole is not a source of further
  // pairs: one of the two is wrong and nothing here tells which, so what is
  // read off the map would add the wrong one's errors to Σ3. It disagrees
  // when most of the Σ3 it was made from lies where it turns over
  // (map_turns_over, below), or when it turns the other way than Σ3 was kept
  // (pfc-dense's map_orientation_differs; pfc-dense does not say so of a
  // map made without most of Σ3, whose orientation record then describes
  // the pairs the map left out). The pairs such a map makes, added or
  // replacing, are withheld (counted and listed, with why) and Σ3 goes out
  // as it came, less the pairs the map was made without.
  const int n3 = static_cast<int>(kept.size());
  const bool turns_over = n3 > 0 && 2 * out.n_sigma3_reversed > n3;
  auto map_warns = [&](const char* code) {
    return std::any_of(map.warnings.begin(), map.warnings.end(), [&](const json& w) {
      return w.is_object() && w.value("severity", std::string()) == "untrusted" && w.contains("code") &&
             w["code"] == code;
    });
  };
  json withheld_because = json::array();
  if (map_warns("map_orientation_differs")) withheld_because.push_back("map_orientation_differs");
  if (turns_over) withheld_because.push_back("map_turns_over");
  const bool withhold = !withheld_because.empty();
  // The replacements where the map turns as it does as a whole; the features
  // they free are open for the added pairs, those they take are not.
  std::vector<Replacement> replacements;
  for (const Replacement& r : candidates)
    if (!turned(r.mutual)) replacements.push_back(r);
  json withheld = json::array();
  if (withhold) {
    for (const Replacement& r : replacements)
      withheld.push_back(json{{"a", all_mutual[r.mutual].first}, {"b", all_mutual[r.mutual].second},
                              {"replacing", json{{"a", kept[r.kept_index].pair.a}, {"b", kept[r.kept_index].pair.b}}}});
    replacements.clear();
  }
  for (const Replacement& r : replacements)
    fa[static_cast<size_t>(kept[r.kept_index].pair.a)].open = fb[static_cast<size_t>(kept[r.kept_index].pair.b)].open = true;
  for (const Replacement& r : replacements)
    fa[static_cast<size_t>(all_mutual[r.mutual].first)].open = fb[static_cast<size_t>(all_mutual[r.mutual].second)].open = false;
  // The pairs of open features; left out where the map turns the other way,
  // withheld when the map disagrees with Σ3.
  std::vector<std::pair<int, int>> added;
  json reversed = json::array();
  for (size_t m = 0; m < nm; ++m) {
    const auto [i, j] = all_mutual[m];
    if (!fa[static_cast<size_t>(i)].open || !fb[static_cast<size_t>(j)].open) continue;
    if (turned(m)) {
      ++out.n_reversed;
      reversed.push_back(json{{"a", i}, {"b", j}, {"direct_share_a", share_a[m]}, {"direct_share_b", share_b[m]}});
    } else if (withhold) {
      withheld.push_back(json{{"a", i}, {"b", j}});
    } else {
      added.emplace_back(i, j);
    }
  }
  out.n_withheld = static_cast<int>(withheld.size());
  auto map_pair = [&](int i, int j) {
    MatchPair p;
    p.pair = {i, j};
    p.origin = PairOrigin::Dense;
    p.cost = pair_cost(i, j);
    return p;
  };
  json replaced = json::array();
  out.matches.pairs = kept;
  for (const Replacement& r : replacements) {
    MatchPair& p = out.matches.pairs[r.kept_index];
    const auto [i, j] = all_mutual[r.mutual];
    replaced.push_back(json{{"a", p.pair.a}, {"b", p.pair.b}, {"by", json{{"a", i}, {"b", j}}}});
    p = map_pair(i, j);
  }
  out.n_replaced = static_cast<int>(replacements.size());
  for (const auto& [i, j] : added) out.matches.pairs.push_back(map_pair(i, j));
  out.n_added = static_cast<int>(added.size());
  // The map's own warnings (pfc-dense's, not those it copied from Σ3) join
  // the result's, where users look.
  // (Only well-formed ones: a pfc.matches warning is an object with a message.)
  for (const json& w : map.warnings)
    if (w.is_object() && w.contains("message") && w["message"].is_string() &&
        std::find(out.matches.warnings.begin(), out.matches.warnings.end(), w) == out.matches.warnings.end())
      out.matches.warnings.push_back(w);
  // Most of Σ3 where its own map turns over: the map and Σ3 disagree on the
  // orientation (docs/DESIGN.md, "Where the map turns over").
  if (turns_over) {
    if (!out.matches.warnings.is_array()) out.matches.warnings = json::array();
    out.matches.warnings.push_back(
        json{{"code", "map_turns_over"},
             {"severity", "untrusted"},
             {"n_sigma3", n3},
             {"n_sigma3_reversed", out.n_sigma3_reversed},
             {"message", std::to_string(out.n_sigma3_reversed) + " of Σ3's " + std::to_string(n3) +
                             " pairs lie where the dense map turns against its own orientation: the map and "
                             "Σ3 disagree there (a mirrored region of the map, or mirrored pairs in Σ3), "
                             "either may not be trusted"}});
  }
  out.matches.history["pair"] = to_json(params);
  json& s = out.matches.summary;
  if (!s.is_object()) s = json::object();
  s["n_pairs"] = out.matches.pairs.size();
  s["map_pairs"] = json{{"n_sigma3", sigma3.pairs.size()},
                        {"n_dropped", out.n_dropped},
                        {"dropped", dropped},
                        {"n_added", out.n_added},
                        {"n_replaced", out.n_replaced},
                        {"replaced", replaced},
                        {"n_withheld", out.n_withheld},
                        {"withheld", withheld},
                        {"withheld_because", withheld_because},
                        {"radius", params.radius},
                        {"map_orientation", map.orientation},
                        {"orientation_radius", params.orientation_radius},
                        {"n_reversed", out.n_reversed},
                        {"reversed", reversed},
                        {"n_sigma3_reversed", out.n_sigma3_reversed},
                        {"sigma3_reversed", sigma3_reversed}};
  return out;
}

}  // namespace pfc
