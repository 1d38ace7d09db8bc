#include "matching/hungarian.h"

#include <algorithm>
#include <cmath>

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

// Appends to `out` the k cheapest finite entries of `line` (the costs of one
// row or column, by index), each as (index, other) or (other, index).
template <class Line>
void add_cheapest(const Line& line, int k, int other, bool line_is_row,
                  std::vector<std::pair<double, int>>& scratch,
                  std::vector<std::pair<int, int>>& out) {
  scratch.clear();
  for (Eigen::Index j = 0; j < line.size(); ++j)
    if (std::isfinite(line[j])) scratch.push_back({line[j], static_cast<int>(j)});
  const int take = std::min<int>(k, static_cast<int>(scratch.size()));
  std::partial_sort(scratch.begin(), scratch.begin() + take, scratch.end());
  for (int e = 0; e < take; ++e)
    out.push_back(line_is_row ? std::make_pair(other, scratch[e].second)
                              : std::make_pair(scratch[e].second, other));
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

std::vector<std::pair<int, int>> best_partners(const Eigen::MatrixXd& cost, int k) {
  std::vector<std::pair<int, int>> out;
  if (k <= 0) return out;
  std::vector<std::pair<double, int>> scratch;
  for (Eigen::Index r = 0; r < cost.rows(); ++r)
    add_cheapest(cost.row(r), k, static_cast<int>(r), true, scratch, out);
  for (Eigen::Index c = 0; c < cost.cols(); ++c)
    add_cheapest(cost.col(c), k, static_cast<int>(c), false, scratch, out);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace pfc
