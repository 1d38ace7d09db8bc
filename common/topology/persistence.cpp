#include "topology/persistence.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "core/error.h"
#include "topology/union_find.h"

namespace pfc {

namespace {


void sort_pairs(std::vector<PersistencePair>& pairs) {
  std::sort(pairs.begin(), pairs.end(), [](const PersistencePair& a, const PersistencePair& b) {
    if (a.type != b.type) return a.type < b.type;
    if (a.persistence != b.persistence) return a.persistence > b.persistence;
    if (a.birth_vertex != b.birth_vertex) return a.birth_vertex < b.birth_vertex;
    return a.birth_cell < b.birth_cell;
  });
}

// Throws unless `field` has n finite values.
void check_field(const std::vector<double>& field, int n) {
  if (static_cast<int>(field.size()) != n)
    throw Error("the field has " + std::to_string(field.size()) + " values for " + std::to_string(n) +
                " vertices");
  for (double x : field)
    if (!std::isfinite(x)) throw Error("the field has a non-finite value");
}

// Each triangle's key: its vertices' ranks, decreasing (#F).
std::vector<std::array<int, 3>> triangle_keys(const CellComplex& complex, const std::vector<int>& rank) {
  const int nt = complex.n_triangles();
  std::vector<std::array<int, 3>> tri_key(static_cast<size_t>(nt));
  for (int t = 0; t < nt; ++t) {
    auto& k = tri_key[t];
    for (int i = 0; i < 3; ++i) k[i] = rank[complex.triangles[t][i]];
    std::sort(k.begin(), k.end(), std::greater<int>());
  }
  return tri_key;
}

// The edge ids in increasing key order, an edge's key being its (higher, lower) vertex ranks.
std::vector<int> edges_in_order(const CellComplex& complex, const std::vector<int>& rank) {
  std::vector<int> edge_order(static_cast<size_t>(complex.n_edges()));
  std::iota(edge_order.begin(), edge_order.end(), 0);
  auto edge_key = [&](int e) {
    const int a = rank[complex.edges[e][0]], b = rank[complex.edges[e][1]];
    return std::make_pair(std::max(a, b), std::min(a, b));
  };
  std::sort(edge_order.begin(), edge_order.end(), [&](int a, int b) { return edge_key(a) < edge_key(b); });
  return edge_order;
}

// The highest-ranked vertex of each set of `sets` (over vertices), at the set's root.
std::vector<int> highest_by_root(DisjointSets& sets, const std::vector<int>& rank) {
  const int nv = static_cast<int>(rank.size());
  std::vector<int> highest(static_cast<size_t>(nv));
  std::iota(highest.begin(), highest.end(), 0);
  for (int v = 0; v < nv; ++v) {
    const int root = sets.find(v);
    if (rank[v] > rank[highest[root]]) highest[root] = v;
  }
  return highest;
}

// One sweep of the elder rule, minima or maxima alike: visits the cells in
// `order` (front to back; back to front when `descending`), joins the two
// components at the ends of each and reports the younger one's oldest node
// as dying there; the elder component's root survives.
//   ends(cell, a, b): sets the two nodes the cell joins; false skips the cell
//   older(x, y): node x was born before node y (x != y)
//   dies(dying, cell): the class born at node `dying` dies at `cell`
template <class Ends, class Older, class Dies>
void elder_sweep(const std::vector<int>& order, bool descending, DisjointSets& sets, const std::vector<int>& oldest,
                 Ends ends, Older older, Dies dies) {
  const int n = static_cast<int>(order.size());
  for (int i = 0; i < n; ++i) {
    const int cell = order[static_cast<size_t>(descending ? n - 1 - i : i)];
    int a, b;
    if (!ends(cell, a, b)) continue;
    a = sets.find(a);
    b = sets.find(b);
    if (a == b) continue;
    if (!older(oldest[a], oldest[b])) std::swap(a, b);  // a is elder
    dies(oldest[b], cell);
    sets.parent[b] = a;
  }
}

}  // namespace

PersistenceResult compute_persistence(const CellComplex& complex, const std::vector<double>& field,
                                      bool include_trivial) {
  const int nv = complex.n_vertices, ne = complex.n_edges(), nt = complex.n_triangles();
  check_field(field, nv);
  const std::vector<int> rank = vertex_ranks(field);
  auto top = [&](int a, int b) { return rank[a] > rank[b] ? a : b; };  // higher of two vertices
  auto edge_top = [&](int e) { return top(complex.edges[e][0], complex.edges[e][1]); };
  auto tri_top = [&](int t) {
    const auto& tv = complex.triangles[t];
    return top(top(tv[0], tv[1]), tv[2]);
  };

  const std::vector<std::array<int, 3>> tri_key = triangle_keys(complex, rank);
  const std::vector<int> edge_order = edges_in_order(complex, rank);

  PersistenceResult result;
  std::vector<char> edge_used(static_cast<size_t>(ne), 0);  // killed a 0- or dual 0-class
  // The highest vertex of a birth cell: a vertex (minima) or a triangle (maxima).
  auto peak_of = [&](int type, int cell) { return type == 0 ? cell : tri_top(cell); };
  // The class of type 0 (minimum) or 1 (maximum) born at cell `dying` dies at edge e.
  auto dies = [&](int type, int dying, int e) {
    edge_used[e] = 1;
    const int peak = peak_of(type, dying), saddle = edge_top(e);
    if (!include_trivial && peak == saddle) return;
    PersistencePair p;
    p.type = type;
    p.birth_cell = dying;
    p.birth_vertex = peak;
    p.death_cell = e;
    p.death_vertex = saddle;
    p.birth_value = field[peak];
    p.death_value = field[saddle];
    p.persistence = type == 0 ? p.death_value - p.birth_value : p.birth_value - p.death_value;
    result.pairs.push_back(p);
  };

  // Minima: sublevel sets, vertices joined by edges in increasing order.
  DisjointSets vsets(nv);
  std::vector<int> oldest(static_cast<size_t>(nv));
  std::iota(oldest.begin(), oldest.end(), 0);
  elder_sweep(
      edge_order, false, vsets, oldest,
      [&](int e, int& a, int& b) {
        a = complex.edges[e][0];
        b = complex.edges[e][1];
        return true;
      },
      [&](int x, int y) { return rank[x] < rank[y]; }, [&](int dying, int e) { dies(0, dying, e); });
  const std::vector<int> highest = highest_by_root(vsets, rank);
  auto component_range = [&](int v) {
    const int root = vsets.find(v);
    return field[highest[root]] - field[oldest[root]];
  };

  // Maxima: superlevel sets over triangles, joined across edges in decreasing
  // order; node nt is "outside", older than all.
  DisjointSets tsets(nt + 1);
  std::vector<int> t_oldest(static_cast<size_t>(nt) + 1);
  std::iota(t_oldest.begin(), t_oldest.end(), 0);
  elder_sweep(
      edge_order, true, tsets, t_oldest,
      [&](int e, int& a, int& b) {
        const auto& et = complex.edge_triangles[e];
        a = et[0];
        b = et[1] < 0 ? nt : et[1];
        return et[0] >= 0;  // false: an edge of no triangle
      },
      [&](int x, int y) {
        if (x == nt) return true;
        if (y == nt) return false;
        return tri_key[x] > tri_key[y];
      },
      [&](int dying, int e) { dies(1, dying, e); });

  // Essential classes: a component's oldest minimum; the oldest maximum of a
  // component not joined to the outside (closed).
  for (int type = 0; type < 2; ++type) {
    DisjointSets& sets = type == 0 ? vsets : tsets;
    const std::vector<int>& born = type == 0 ? oldest : t_oldest;
    const int n_nodes = type == 0 ? nv : nt;  // not the outside node
    for (int x = 0; x < n_nodes; ++x) {
      if (sets.find(x) != x) continue;
      PersistencePair p;
      p.type = type;
      p.birth_cell = born[x];
      p.birth_vertex = peak_of(type, born[x]);
      p.birth_value = field[p.birth_vertex];
      p.essential = true;
      p.persistence = component_range(p.birth_vertex);
      result.pairs.push_back(p);
    }
  }
  for (int e : edge_order)
    if (!edge_used[e]) result.essential_saddles.push_back({e, edge_top(e), field[edge_top(e)]});
  sort_pairs(result.pairs);
  return result;
}

PersistenceResult compute_persistence(const MorseResult& morse) {
  const auto& cc = morse.critical;
  const int n = static_cast<int>(cc.size());
  const int outside = n;
  // Critical cells are in increasing key order: a smaller index is an older
  // minimum, a larger index an older maximum; the outside node is the oldest maximum.
  DisjointSets sets(n + 1);
  std::vector<int> oldest(static_cast<size_t>(n) + 1);
  std::iota(oldest.begin(), oldest.end(), 0);
  std::vector<char> used(static_cast<size_t>(n), 0);
  auto range_of = [&](int vertex) {
    const ComponentExtent& ce = morse.components[morse.component[vertex]];
    return ce.max_value - ce.min_value;
  };
  PersistenceResult result;
  // The pair of extremum `birth` killed by saddle `death`; type 0 = minimum, 1 = maximum.
  auto record = [&](int type, const CriticalCell& birth, const CriticalCell& death) {
    PersistencePair p;
    p.type = type;
    p.birth_cell = birth.id;
    p.birth_vertex = birth.vertex;
    p.death_cell = death.id;
    p.death_vertex = death.vertex;
    p.birth_value = birth.value;
    p.death_value = death.value;
    p.persistence = type == 0 ? p.death_value - p.birth_value : p.birth_value - p.death_value;
    result.pairs.push_back(p);
  };
  std::vector<int> saddles;  // critical indices of the saddles, increasing
  for (int s = 0; s < n; ++s)
    if (cc[s].dim == 1) saddles.push_back(s);
  for (int type = 0; type < 2; ++type)
    elder_sweep(
        saddles, /*descending=*/type == 1, sets, oldest,
        [&](int s, int& a, int& b) {
          if (type == 0) {  // the minima at the two ends
            a = cc[s].down[0];
            b = cc[s].down[1];
          } else {  // the maxima on the two sides; -1 = the boundary, i.e. outside
            a = cc[s].up[0] < 0 ? outside : cc[s].up[0];
            b = cc[s].up[1] < 0 ? outside : cc[s].up[1];
          }
          return true;
        },
        [&](int x, int y) { return type == 0 ? x < y : x > y; },  // the outside node is the oldest maximum
        [&](int dying, int s) {
          used[s] = 1;
          record(type, cc[dying], cc[s]);
        });
  for (int i = 0; i < n; ++i) {
    const CriticalCell& c = cc[i];
    if (c.dim == 1) {
      if (!used[i]) result.essential_saddles.push_back({c.id, c.vertex, c.value});
      continue;
    }
    if (sets.find(i) != i) continue;
    PersistencePair p;
    p.type = c.dim == 0 ? 0 : 1;
    p.birth_cell = c.id;
    p.birth_vertex = c.vertex;
    p.birth_value = c.value;
    p.essential = true;
    p.persistence = range_of(c.vertex);
    result.pairs.push_back(p);
  }
  sort_pairs(result.pairs);
  return result;
}

double field_scale(const std::vector<double>& field, const PersistenceParams& params) {
  const double lo = params.scale_low_quantile, hi = params.scale_high_quantile;
  if (!(lo >= 0.0 && hi <= 1.0 && lo <= hi))
    throw Error("the scale quantiles must satisfy 0 <= low <= high <= 1 (got " +
                std::to_string(lo) + ", " + std::to_string(hi) + ")");
  if (field.empty()) return 1.0;
  std::vector<double> sorted(field);
  std::sort(sorted.begin(), sorted.end());
  auto quantile = [&](double q) {
    const double pos = q * static_cast<double>(sorted.size() - 1);
    const size_t i = static_cast<size_t>(std::floor(pos));
    const size_t j = std::min(i + 1, sorted.size() - 1);
    return sorted[i] + (pos - static_cast<double>(i)) * (sorted[j] - sorted[i]);
  };
  double scale = quantile(hi) - quantile(lo);
  if (!(scale > 0.0)) scale = sorted.back() - sorted.front();
  if (!(scale > 0.0) || !std::isfinite(scale)) scale = 1.0;
  return scale;
}

std::vector<PersistentFeature> select_features(const PersistenceResult& persistence, double scale,
                                     const PersistenceParams& params,
                                     const std::vector<std::array<double, 3>>& positions) {
  if (!(scale > 0.0)) throw Error("select_features: the scale must be positive");
  std::vector<PersistentFeature> candidates;
  for (const PersistencePair& p : persistence.pairs) {
    const double rel = p.persistence / scale;
    if (!(rel > params.kappa)) continue;
    PersistentFeature f;
    f.vertex = p.birth_vertex;
    f.type = p.type;
    f.value = p.birth_value;
    f.persistence = rel;
    candidates.push_back(f);
  }
  std::sort(candidates.begin(), candidates.end(), [](const PersistentFeature& a, const PersistentFeature& b) {
    if (a.persistence != b.persistence) return a.persistence > b.persistence;
    if (a.vertex != b.vertex) return a.vertex < b.vertex;
    return a.type < b.type;
  });
  if (!(params.min_separation > 0.0)) return candidates;
  std::vector<PersistentFeature> kept;
  const double d2 = params.min_separation * params.min_separation;
  for (const PersistentFeature& f : candidates) {
    if (f.vertex < 0 || f.vertex >= static_cast<int>(positions.size()))
      throw Error("select_features: min_separation needs the position of vertex " +
                  std::to_string(f.vertex));
    const auto& x = positions[f.vertex];
    bool far = true;
    for (const PersistentFeature& k : kept) {
      if (k.type != f.type) continue;
      const auto& y = positions[k.vertex];
      const double dx = x[0] - y[0], dy = x[1] - y[1], dz = x[2] - y[2];
      if (dx * dx + dy * dy + dz * dz < d2) {
        far = false;
        break;
      }
    }
    if (far) kept.push_back(f);
  }
  return kept;
}

void add_persistence_payload(nlohmann::json& doc, const PersistenceResult& persistence,
                             const std::vector<PersistentFeature>& features, double scale,
                             const PersistenceParams& params, const std::string& field_name) {
  using nlohmann::json;
  auto type_name = [](int type) { return type == 0 ? "min" : "max"; };
  doc["field"] = field_name;
  doc["scale"] = json{
      {"value", scale},
      {"low_quantile", params.scale_low_quantile},
      {"high_quantile", params.scale_high_quantile},
      {"definition",
       "quantile(high_quantile) - quantile(low_quantile) of the field values over all "
       "vertices (linear interpolation); relative persistence and kappa are persistence / value"}};
  doc["kappa"] = params.kappa;
  json pairs = json::array();
  int n_min = 0, n_max = 0;
  for (const PersistencePair& p : persistence.pairs) {
    (p.type == 0 ? n_min : n_max)++;
    pairs.push_back(json{
        {"type", type_name(p.type)},
        {"birth", json{{"vertex", p.birth_vertex}, {"value", p.birth_value}}},
        {"death", p.essential ? json(nullptr)
                              : json{{"vertex", p.death_vertex}, {"value", p.death_value}}},
        {"essential", p.essential},
        {"persistence", p.persistence},
        {"relative_persistence", p.persistence / scale}});
  }
  doc["pairs"] = pairs;
  json saddles = json::array();
  for (const EssentialSaddle& s : persistence.essential_saddles)
    saddles.push_back(json{{"vertex", s.vertex}, {"value", s.value}});
  doc["essential_saddles"] = saddles;
  json feats = json::array();
  int f_min = 0, f_max = 0;
  for (const PersistentFeature& f : features) {
    (f.type == 0 ? f_min : f_max)++;
    feats.push_back(json{{"vertex", f.vertex},
                         {"type", type_name(f.type)},
                         {"value", f.value},
                         {"persistence", f.persistence}});
  }
  doc["features"] = feats;
  doc["counts"] = json{{"min_pairs", n_min},
                       {"max_pairs", n_max},
                       {"essential_saddles", static_cast<int>(persistence.essential_saddles.size())},
                       {"features", static_cast<int>(features.size())},
                       {"feature_minima", f_min},
                       {"feature_maxima", f_max}};
}

PersistenceRun run_persistence(const CriticalDocument& critical, const PersistenceParams& params) {
  PersistenceRun out;
  out.persistence = compute_persistence(critical.morse);
  out.scale = field_scale(critical.field, params);
  out.features = select_features(out.persistence, out.scale, params, critical.positions);
  return out;
}

}  // namespace pfc
