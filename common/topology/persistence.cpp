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

}  // namespace

PersistenceResult compute_persistence(const CellComplex& complex, const std::vector<double>& field,
                                      bool include_trivial) {
  const int nv = complex.n_vertices, ne = complex.n_edges(), nt = complex.n_triangles();
  if (static_cast<int>(field.size()) != nv)
    throw Error("the field has " + std::to_string(field.size()) + " values for " +
                std::to_string(nv) + " vertices");
  for (double x : field)
    if (!std::isfinite(x)) throw Error("the field has a non-finite value");
  const std::vector<int> rank = vertex_ranks(field);
  auto top = [&](int a, int b) { return rank[a] > rank[b] ? a : b; };  // higher of two vertices
  auto edge_top = [&](int e) { return top(complex.edges[e][0], complex.edges[e][1]); };
  auto tri_top = [&](int t) {
    const auto& tv = complex.triangles[t];
    return top(top(tv[0], tv[1]), tv[2]);
  };

  // Keys: edge (hi, lo); triangle (r0 > r1 > r2).
  std::vector<std::array<int, 3>> tri_key(static_cast<size_t>(nt));
  for (int t = 0; t < nt; ++t) {
    auto& k = tri_key[t];
    for (int i = 0; i < 3; ++i) k[i] = rank[complex.triangles[t][i]];
    std::sort(k.begin(), k.end(), std::greater<int>());
  }
  std::vector<int> edge_order(static_cast<size_t>(ne));
  std::iota(edge_order.begin(), edge_order.end(), 0);
  auto edge_key = [&](int e) {
    const int a = rank[complex.edges[e][0]], b = rank[complex.edges[e][1]];
    return std::make_pair(std::max(a, b), std::min(a, b));
  };
  std::sort(edge_order.begin(), edge_order.end(),
            [&](int a, int b) { return edge_key(a) < edge_key(b); });

  PersistenceResult result;
  std::vector<char> edge_used(static_cast<size_t>(ne), 0);  // killed a 0- or dual 0-class

  // Minima: sublevel sets.
  DisjointSets vsets(nv);
  std::vector<int> oldest(static_cast<size_t>(nv)), highest(static_cast<size_t>(nv));
  std::iota(oldest.begin(), oldest.end(), 0);
  std::iota(highest.begin(), highest.end(), 0);
  for (int e : edge_order) {
    int a = vsets.find(complex.edges[e][0]), b = vsets.find(complex.edges[e][1]);
    if (a == b) continue;
    if (rank[oldest[a]] > rank[oldest[b]]) std::swap(a, b);  // a is elder
    edge_used[e] = 1;
    const int dying = oldest[b], saddle = edge_top(e);
    if (include_trivial || dying != saddle) {
      PersistencePair p;
      p.type = 0;
      p.birth_cell = p.birth_vertex = dying;
      p.death_cell = e;
      p.death_vertex = saddle;
      p.birth_value = field[dying];
      p.death_value = field[saddle];
      p.persistence = p.death_value - p.birth_value;
      result.pairs.push_back(p);
    }
    vsets.parent[b] = a;
    highest[a] = top(highest[a], highest[b]);
  }
  auto component_range = [&](int v) {
    const int root = vsets.find(v);
    return field[highest[root]] - field[oldest[root]];
  };
  for (int v = 0; v < nv; ++v) {
    if (vsets.find(v) != v) continue;
    PersistencePair p;
    p.type = 0;
    p.birth_cell = p.birth_vertex = oldest[v];
    p.birth_value = field[oldest[v]];
    p.essential = true;
    p.persistence = component_range(v);
    result.pairs.push_back(p);
  }

  // Maxima: superlevel sets over triangles; node nt is "outside", older than all.
  DisjointSets tsets(nt + 1);
  std::vector<int> t_oldest(static_cast<size_t>(nt) + 1);
  std::iota(t_oldest.begin(), t_oldest.end(), 0);
  auto elder = [&](int x, int y) {  // true if triangle node x is older than y
    if (x == nt) return true;
    if (y == nt) return false;
    return tri_key[x] > tri_key[y];
  };
  for (auto it = edge_order.rbegin(); it != edge_order.rend(); ++it) {
    const int e = *it;
    const auto& et = complex.edge_triangles[e];
    if (et[0] < 0) continue;  // an edge of no triangle
    int a = tsets.find(et[0]), b = tsets.find(et[1] < 0 ? nt : et[1]);
    if (a == b) continue;
    if (!elder(t_oldest[a], t_oldest[b])) std::swap(a, b);  // a is elder
    edge_used[e] = 1;
    const int dying = t_oldest[b], saddle = edge_top(e), peak = tri_top(dying);
    if (include_trivial || peak != saddle) {
      PersistencePair p;
      p.type = 1;
      p.birth_cell = dying;
      p.birth_vertex = peak;
      p.death_cell = e;
      p.death_vertex = saddle;
      p.birth_value = field[peak];
      p.death_value = field[saddle];
      p.persistence = p.birth_value - p.death_value;
      result.pairs.push_back(p);
    }
    tsets.parent[b] = a;
  }
  for (int t = 0; t < nt; ++t) {
    if (tsets.find(t) != t) continue;  // also skips components joined to the outside
    PersistencePair p;
    p.type = 1;
    p.birth_cell = t_oldest[t];
    p.birth_vertex = tri_top(t_oldest[t]);
    p.birth_value = field[p.birth_vertex];
    p.essential = true;
    p.persistence = component_range(p.birth_vertex);
    result.pairs.push_back(p);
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
  for (int s = 0; s < n; ++s) {
    if (cc[s].dim != 1) continue;
    int a = sets.find(cc[s].down[0]), b = sets.find(cc[s].down[1]);
    if (a == b) continue;
    if (oldest[a] > oldest[b]) std::swap(a, b);
    used[s] = 1;
    record(0, cc[oldest[b]], cc[s]);
    sets.parent[b] = a;
  }
  for (int s = n - 1; s >= 0; --s) {
    if (cc[s].dim != 1) continue;
    auto node = [&](int k) { return sets.find(cc[s].up[k] < 0 ? outside : cc[s].up[k]); };
    int a = node(0), b = node(1);
    if (a == b) continue;
    if (oldest[a] < oldest[b]) std::swap(a, b);  // outside (index n) is the oldest
    used[s] = 1;
    record(1, cc[oldest[b]], cc[s]);
    sets.parent[b] = a;
  }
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
