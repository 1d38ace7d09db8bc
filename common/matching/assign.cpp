#include "matching/assign.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.h"

namespace pfc {

double dissimilarity(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size())
    throw Error("dissimilarity: feature vectors of different lengths (" +
                std::to_string(a.size()) + " and " + std::to_string(b.size()) + ")");
  if (a.empty()) throw Error("dissimilarity: empty feature vectors");
  double sum = 0;
  for (size_t j = 0; j < a.size(); ++j) sum += std::abs(a[j] - b[j]);
  return sum / static_cast<double>(a.size());
}

Eigen::MatrixXd dissimilarity_matrix(const std::vector<std::vector<double>>& a,
                                     const std::vector<std::vector<double>>& b) {
  Eigen::MatrixXd psi(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) psi(i, j) = dissimilarity(a[i], b[j]);
  return psi;
}

Dissimilarity parse_dissimilarity(const std::string& name) {
  if (name == "vectors") return Dissimilarity::Vectors;
  if (name == "area") return Dissimilarity::Area;
  throw Error("unknown dissimilarity '" + name + "' (expected one of: vectors, area)");
}

std::string to_string(Dissimilarity d) { return d == Dissimilarity::Area ? "area" : "vectors"; }

std::vector<std::string> dissimilarity_names() { return {"vectors", "area"}; }

std::vector<double> area_function(const std::vector<double>& f, double s, double r0, int steps) {
  if (!(s > 0) || !(r0 > 0) || steps < 1) throw Error("area function: needs s > 0, r0 > 0 and steps >= 1");
  if (f.empty()) throw Error("area function: empty feature vector");
  // g = s (1/f - 1) decreases along the non-decreasing f, so the entries
  // within r are a suffix of f: f >= 1/(1 + r/s). Unreachable samples (f = 0) never count.
  std::vector<double> out(static_cast<size_t>(steps));
  const double per_sample = s * s / static_cast<double>(f.size());
  for (int k = 1; k <= steps; ++k) {
    const double r = r0 * k / steps;
    const double f_min = 1.0 / (1.0 + r / s);
    const auto first = std::lower_bound(f.begin(), f.end(), f_min);
    out[static_cast<size_t>(k - 1)] = per_sample * static_cast<double>(f.end() - first);
  }
  return out;
}

Eigen::MatrixXd psi_matrix(const Descriptors& a, const Descriptors& b, const AssignParams& params) {
  if (params.dissimilarity == Dissimilarity::Vectors) return dissimilarity_matrix(a.vectors, b.vectors);
  if (!(params.area_radius > 0)) throw Error("assign: the area radius must be > 0");
  const double r0 = params.area_radius * std::max(a.side.scale, b.side.scale);
  auto functions = [&](const Descriptors& d) {
    std::vector<std::vector<double>> out;
    out.reserve(d.vectors.size());
    for (const auto& f : d.vectors) out.push_back(area_function(f, d.side.scale, r0, params.area_steps));
    return out;
  };
  const auto fa = functions(a), fb = functions(b);
  Eigen::MatrixXd psi = dissimilarity_matrix(fa, fb);
  return psi / (3.14159265358979323846 * r0 * r0);
}

std::vector<FeatureType> feature_types(const FeatureSide& side) {
  std::vector<FeatureType> types;
  types.reserve(side.features.size());
  for (const Feature& x : side.features) types.push_back(x.type);
  return types;
}

Eigen::MatrixXd forbid_mixed_types(Eigen::MatrixXd cost, const std::vector<FeatureType>& row_types,
                                   const std::vector<FeatureType>& col_types) {
  for (size_t i = 0; i < row_types.size(); ++i)
    for (size_t j = 0; j < col_types.size(); ++j)
      if (row_types[i] != col_types[j]) cost(i, j) = kForbidden;
  return cost;
}

namespace {

void check_vectors(const Descriptors& a, const Descriptors& b) {
  if (a.vectors.size() != a.side.features.size() || b.vectors.size() != b.side.features.size())
    throw Error("assign: number of feature vectors differs from number of features");
}

// Ψ with the pairs of different types forbidden unless mixed types are allowed.
Eigen::MatrixXd allowed_cost(const Eigen::MatrixXd& psi, const Descriptors& a, const Descriptors& b,
                             const AssignParams& params) {
  if (params.allow_mixed_types) return psi;
  return forbid_mixed_types(psi, feature_types(a.side), feature_types(b.side));
}

std::vector<MatchPair> assign_from(const Eigen::MatrixXd& psi, const Descriptors& a,
                                   const Descriptors& b, const AssignParams& params) {
  const Assignment assignment = solve_assignment(allowed_cost(psi, a, b, params));
  std::vector<MatchPair> pairs;
  for (size_t i = 0; i < a.side.features.size(); ++i) {
    const int j = assignment.row_to_col[i];
    if (j < 0) continue;
    MatchPair m;
    m.pair = {static_cast<int>(i), j};
    m.cost = psi(i, j);
    m.origin = PairOrigin::Assignment;
    pairs.push_back(m);
  }
  return pairs;
}

std::vector<MatchPair> alternatives_from(const Eigen::MatrixXd& psi, const Descriptors& a,
                                         const Descriptors& b, const std::vector<MatchPair>& assigned,
                                         const AssignParams& params) {
  std::vector<MatchPair> out;
  if (params.alternatives <= 0 || a.vectors.empty() || b.vectors.empty()) return out;
  std::vector<std::pair<int, int>> chosen;
  for (const MatchPair& p : assigned) chosen.push_back({p.pair.a, p.pair.b});
  std::sort(chosen.begin(), chosen.end());
  for (const auto& ij : best_partners(allowed_cost(psi, a, b, params), params.alternatives)) {
    if (std::binary_search(chosen.begin(), chosen.end(), ij)) continue;
    MatchPair p;
    p.pair = {ij.first, ij.second};
    p.cost = psi(ij.first, ij.second);
    p.origin = PairOrigin::Alternative;
    out.push_back(p);
  }
  std::stable_sort(out.begin(), out.end(), [](const MatchPair& l, const MatchPair& r) { return l.cost < r.cost; });
  return out;
}

}  // namespace

std::vector<MatchPair> assign_features(const Descriptors& a, const Descriptors& b,
                                       const AssignParams& params) {
  check_vectors(a, b);
  return assign_from(psi_matrix(a, b, params), a, b, params);
}

std::vector<MatchPair> alternative_pairs(const Descriptors& a, const Descriptors& b,
                                         const std::vector<MatchPair>& assigned,
                                         const AssignParams& params) {
  check_vectors(a, b);
  if (params.alternatives <= 0 || a.vectors.empty() || b.vectors.empty()) return {};
  return alternatives_from(psi_matrix(a, b, params), a, b, assigned, params);
}

json to_json(const AssignParams& params) {
  return json{{"allow_mixed_types", params.allow_mixed_types},
              {"dissimilarity", to_string(params.dissimilarity)},
              {"area_radius", params.area_radius},
              {"area_steps", params.area_steps},
              {"alternatives", params.alternatives}};
}

namespace {

std::string percent(double share) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g %%", 100.0 * share);
  return buf;
}

void add_side_warnings(json& out, const ComponentSummary& s, const std::string& side) {
  if (!s.restricts()) return;
  const json numbers{{"n_components", s.n_components},
                     {"n_stray_vertices", s.n_stray_vertices},
                     {"area_share_kept", s.area_share_kept},
                     {"largest_ignored_ratio", s.largest_ignored_ratio}};
  auto warning = [&](const char* code, const char* severity, const std::string& message) {
    json w = numbers;
    w["code"] = code;
    w["mesh"] = side;
    w["severity"] = severity;
    w["message"] = message;
    return w;
  };
  if (s.n_kept == 0) {
    out.push_back(warning("no_surface", "untrusted", "mesh " + side + " has no face: there is nothing to match"));
    return;
  }
  const int ignored = s.n_components - s.n_kept;
  std::string what;
  if (ignored > 0) what = std::to_string(ignored) + (ignored == 1 ? " other component" : " other components");
  if (s.n_stray_vertices > 0)
    what += (what.empty() ? "" : " and ") + std::to_string(s.n_stray_vertices) +
            (s.n_stray_vertices == 1 ? " vertex" : " vertices") + " without faces";
  out.push_back(warning("components_ignored", "note",
                        "mesh " + side + ": only its largest component (" + percent(s.area_share_kept) +
                            " of the area) was matched; " + what + " ignored"));
  if (ignored > 0 && s.largest_ignored_ratio >= kLargeComponentRatio) {
    json w = warning("large_component_ignored", "untrusted",
                     "mesh " + side + ": an ignored component has " + percent(s.largest_ignored_ratio) +
                         " of the matched one's area (two bodies, or a body in pieces?): the parts matched "
                         "on a and b may not be the same, the result may not be trusted");
    w["threshold"] = kLargeComponentRatio;
    out.push_back(w);
  }
}

}  // namespace

json component_warnings(const std::optional<ComponentSummary>& a, const std::optional<ComponentSummary>& b) {
  json out = json::array();
  if (a) add_side_warnings(out, *a, "a");
  if (b) add_side_warnings(out, *b, "b");
  return out;
}

int count_untrusted(const json& warnings) {
  int n = 0;
  if (warnings.is_array())
    for (const json& w : warnings)
      if (w.is_object() && w.value("severity", std::string()) == "untrusted") ++n;
  return n;
}

Matches run_assign(const Descriptors& a, const Descriptors& b, const AssignParams& params) {
  check_vectors(a, b);
  const Eigen::MatrixXd psi = psi_matrix(a, b, params);
  Matches m;
  m.stage = "sigma1";
  m.a = a.side;
  m.b = b.side;
  m.pairs = assign_from(psi, a, b, params);
  m.alternatives = alternatives_from(psi, a, b, m.pairs, params);
  m.history = json{{"assign", to_json(params)}};
  m.warnings = component_warnings(a.components, b.components);
  double total = 0;
  for (const MatchPair& p : m.pairs) total += p.cost;
  m.summary = json{{"n_features_a", a.side.features.size()},
                   {"n_features_b", b.side.features.size()},
                   {"n_pairs", m.pairs.size()},
                   {"total_cost", total}};
  return m;
}

}  // namespace pfc
