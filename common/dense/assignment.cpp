#include "dense/assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace pfc {

SparseAssignment solve_sparse_assignment(const SparseCosts& costs, int n_cols, const std::vector<double>& fallback_cost,
                                         double epsilon) {
  const int n = costs.rows();
  if (n < 0 || costs.col.size() != costs.cost.size() || static_cast<size_t>(costs.start.back()) != costs.col.size())
    throw Error("sparse assignment: malformed candidate lists");
  if (!(epsilon > 0)) throw Error("sparse assignment: epsilon must be > 0");
  if (fallback_cost.size() != static_cast<size_t>(n)) throw Error("sparse assignment: one fallback cost per row");
  for (size_t e = 0; e < costs.col.size(); ++e) {
    if (costs.col[e] < 0 || costs.col[e] >= n_cols)
      throw Error("sparse assignment: column " + std::to_string(costs.col[e]) + " out of range");
    if (!std::isfinite(costs.cost[e])) throw Error("sparse assignment: a cost is not finite");
  }
  for (double f : fallback_cost) {
    if (!std::isfinite(f)) throw Error("sparse assignment: a fallback cost is not finite");
  }
  SparseAssignment out;
  out.row_to_col.assign(static_cast<size_t>(n), -1);
  if (n == 0) return out;
  std::vector<double> price(static_cast<size_t>(n_cols), 0);
  std::vector<int> holder(static_cast<size_t>(n_cols), -1);
  std::vector<int> queue;
  queue.reserve(static_cast<size_t>(n));
  for (int i = n - 1; i >= 0; --i) queue.push_back(i);
  while (!queue.empty()) {
    const int i = queue.back();
    queue.pop_back();
    // The best and second best value (-cost - price) over the row's columns.
    double v1 = -std::numeric_limits<double>::infinity(), v2 = v1;
    int j1 = -1;
    for (int e = costs.start[static_cast<size_t>(i)]; e < costs.start[static_cast<size_t>(i) + 1]; ++e) {
      const int j = costs.col[static_cast<size_t>(e)];
      const double v = -costs.cost[static_cast<size_t>(e)] - price[static_cast<size_t>(j)];
      if (v > v1) {
        v2 = v1;
        v1 = v;
        j1 = j;
      } else if (v > v2) {
        v2 = v;
      }
    }
    const double vf = -fallback_cost[static_cast<size_t>(i)];
    if (j1 < 0 || vf >= v1) continue;  // the fallback is worth at least every column (prices only rise)
    v2 = std::max(v2, vf);
    ++out.bids;
    price[static_cast<size_t>(j1)] += v1 - v2 + epsilon;
    const int prev = holder[static_cast<size_t>(j1)];
    holder[static_cast<size_t>(j1)] = i;
    out.row_to_col[static_cast<size_t>(i)] = j1;
    if (prev >= 0) {
      out.row_to_col[static_cast<size_t>(prev)] = -1;
      queue.push_back(prev);
    }
    }
  for (int i = 0; i < n; ++i) {
    const int j = out.row_to_col[static_cast<size_t>(i)];
    if (j < 0) {
      ++out.n_fallback;
      out.cost += fallback_cost[static_cast<size_t>(i)];
      continue;
    }
    for (int e = costs.start[static_cast<size_t>(i)]; e < costs.start[static_cast<size_t>(i) + 1]; ++e)
      if (costs.col[static_cast<size_t>(e)] == j) {
        out.cost += costs.cost[static_cast<size_t>(e)];
        break;
      }
  }
  return out;
}

}  // namespace pfc
