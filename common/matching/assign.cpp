#include "matching/assign.h"

#include <set>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace pfc {

namespace {

// Kuhn–Munkres with row/column potentials on a finite n x m matrix, n <= m.
// Returns, for each row, its 0-based column.
std::vector<int> hungarian_rows(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows());
  const int m = static_cast<int>(a.cols());
  const double inf = std::numeric_limits<double>::infinity();
  // 1-based arrays; index 0 is the virtual column / row of the augmenting search.
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
  std::vector<int> p(m + 1, 0);    // p[j]: row (1-based) assigned to column j, 0 = none
  std::vector<int> way(m + 1, 0);  // previous column on the alternating path
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(m + 1, inf);
    std::vector<char> used(m + 1, 0);
    do {
      used[j0] = 1;
      const int i0 = p[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = a(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> row_to_col(n, -1);
  for (int j = 1; j <= m; ++j)
    if (p[j] != 0) row_to_col[p[j] - 1] = j - 1;
  return row_to_col;
}

}  // namespace

Assignment solve_assignment(const Eigen::MatrixXd& cost) {
  const int n_rows = static_cast<int>(cost.rows());
  const int n_cols = static_cast<int>(cost.cols());
  Assignment result;
  result.row_to_col.assign(n_rows, -1);
  result.col_to_row.assign(n_cols, -1);
  if (n_rows == 0 || n_cols == 0) return result;

  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < n_rows; ++i)
    for (int j = 0; j < n_cols; ++j) {
      const double c = cost(i, j);
      if (std::isnan(c)) throw Error("assignment: cost matrix has a NaN entry");
      if (c == -std::numeric_limits<double>::infinity())
        throw Error("assignment: cost matrix has a -inf entry");
      if (c == kForbidden) continue;
      lo = std::min(lo, c);
      hi = std::max(hi, c);
    }
  if (lo > hi) return result;  // everything forbidden

  // Shift finite costs to [0, hi - lo] (every complete assignment uses the
  // same number of entries, so the argmin is unchanged); a forbidden entry
  // costs more than any k finite entries together.
  const int k = std::min(n_rows, n_cols);
  const double big = (hi - lo) * (k + 1) + 1.0;
  const bool transpose = n_rows > n_cols;
  Eigen::MatrixXd a = transpose ? Eigen::MatrixXd(cost.transpose()) : cost;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      a(i, j) = (a(i, j) == kForbidden) ? big : a(i, j) - lo;

  const std::vector<int> small_to_large = hungarian_rows(a);
  for (int s = 0; s < static_cast<int>(small_to_large.size()); ++s) {
    const int l = small_to_large[s];
    const int row = transpose ? l : s;
    const int col = transpose ? s : l;
    if (cost(row, col) == kForbidden) continue;
    result.row_to_col[row] = col;
    result.col_to_row[col] = row;
    result.cost += cost(row, col);
  }
  return result;
}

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

std::vector<MatchPair> assign_features(const Descriptors& a, const Descriptors& b,
                                       const AssignParams& params) {
  const auto& fa = a.side.features;
  const auto& fb = b.side.features;
  if (a.vectors.size() != fa.size() || b.vectors.size() != fb.size())
    throw Error("assign: number of feature vectors differs from number of features");
  const Eigen::MatrixXd psi = psi_matrix(a, b, params);
  Eigen::MatrixXd cost = psi;
  if (!params.allow_mixed_types)
    for (size_t i = 0; i < fa.size(); ++i)
      for (size_t j = 0; j < fb.size(); ++j)
        if (fa[i].type != fb[j].type) cost(i, j) = kForbidden;
  const Assignment assignment = solve_assignment(cost);
  std::vector<MatchPair> pairs;
  for (size_t i = 0; i < fa.size(); ++i) {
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

std::vector<MatchPair> alternative_pairs(const Descriptors& a, const Descriptors& b,
                                         const std::vector<MatchPair>& assigned,
                                         const AssignParams& params) {
  std::vector<MatchPair> out;
  const int na = static_cast<int>(a.vectors.size()), nb = static_cast<int>(b.vectors.size());
  if (params.alternatives <= 0 || na == 0 || nb == 0) return out;
  const Eigen::MatrixXd psi = psi_matrix(a, b, params);
  auto allowed = [&](int i, int j) {
    return params.allow_mixed_types || a.side.features[i].type == b.side.features[j].type;
  };
  std::set<std::pair<int, int>> chosen;
  for (const MatchPair& p : assigned) chosen.insert({p.pair.a, p.pair.b});
  std::set<std::pair<int, int>> extra;
  auto best_k = [&](int n_other, auto cost_of, auto add) {
    std::vector<std::pair<double, int>> row;
    for (int j = 0; j < n_other; ++j) {
      double c = cost_of(j);
      if (std::isfinite(c)) row.push_back({c, j});
    }
    std::sort(row.begin(), row.end());
    for (int k = 0; k < std::min<int>(params.alternatives, static_cast<int>(row.size())); ++k) add(row[k].second);
  };
  for (int i = 0; i < na; ++i)
    best_k(nb, [&](int j) { return allowed(i, j) ? psi(i, j) : kForbidden; },
           [&](int j) { if (!chosen.count({i, j})) extra.insert({i, j}); });
  for (int j = 0; j < nb; ++j)
    best_k(na, [&](int i) { return allowed(i, j) ? psi(i, j) : kForbidden; },
           [&](int i) { if (!chosen.count({i, j})) extra.insert({i, j}); });
  for (const auto& ij : extra) {
    MatchPair p;
    p.pair = {ij.first, ij.second};
    p.cost = psi(ij.first, ij.second);
    p.origin = PairOrigin::Alternative;
    out.push_back(p);
  }
  std::stable_sort(out.begin(), out.end(), [](const MatchPair& l, const MatchPair& r) { return l.cost < r.cost; });
  return out;
}

}  // namespace pfc
