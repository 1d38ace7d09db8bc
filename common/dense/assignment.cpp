#include "dense/assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace pfc {

SparseAssignment solve_sparse_assignment(const SparseCosts& costs, int n_cols, const std::vector<double>& fallback_cost,
                                         double epsilon, const std::vector<int>& capacity) {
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
  if (!capacity.empty() && capacity.size() != static_cast<size_t>(n_cols))
    throw Error("sparse assignment: one capacity per column");
  // Column j's slots: first_slot[j] .. first_slot[j + 1] - 1, each priced and held on its own.
  std::vector<int> first_slot(static_cast<size_t>(n_cols) + 1, 0);
  for (int j = 0; j < n_cols; ++j) {
    const int c = capacity.empty() ? 1 : capacity[static_cast<size_t>(j)];
    if (c < 1) throw Error("sparse assignment: a capacity is below 1");
    first_slot[static_cast<size_t>(j) + 1] = first_slot[static_cast<size_t>(j)] + c;
  }
  SparseAssignment out;
  out.row_to_col.assign(static_cast<size_t>(n), -1);
  if (n == 0) return out;
  const size_t n_slots = static_cast<size_t>(first_slot.back());
  std::vector<double> price(n_slots, 0);
  std::vector<int> holder(n_slots, -1);
  // The cheapest slot of column j; `second`: the price of its next cheapest (infinity with one slot).
  auto cheapest = [&](int j, double& second) {
    int best = first_slot[static_cast<size_t>(j)];
    second = std::numeric_limits<double>::infinity();
    for (int s = best + 1; s < first_slot[static_cast<size_t>(j) + 1]; ++s) {
      if (price[static_cast<size_t>(s)] < price[static_cast<size_t>(best)]) {
        second = price[static_cast<size_t>(best)];
        best = s;
      } else {
        second = std::min(second, price[static_cast<size_t>(s)]);
      }
    }
    return best;
  };
  std::vector<int> queue;
  queue.reserve(static_cast<size_t>(n));
  for (int i = n - 1; i >= 0; --i) queue.push_back(i);
  while (!queue.empty()) {
    const int i = queue.back();
    queue.pop_back();
    // The best and second best value (-cost - price) over the row's columns.
    // (A column's next slot counts as another option.)
    double v1 = -std::numeric_limits<double>::infinity(), v2 = v1;
    int j1 = -1, s1 = -1;
    for (int e = costs.start[static_cast<size_t>(i)]; e < costs.start[static_cast<size_t>(i) + 1]; ++e) {
      const int j = costs.col[static_cast<size_t>(e)];
      double second = 0;
      const int s = cheapest(j, second);
      const double c = costs.cost[static_cast<size_t>(e)];
      const double v = -c - price[static_cast<size_t>(s)];
      if (v > v1) {
        v2 = v1;
        v1 = v;
        j1 = j;
        s1 = s;
      } else if (v > v2) {
        v2 = v;
      }
      v2 = std::max(v2, -c - second);
    }
    const double vf = -fallback_cost[static_cast<size_t>(i)];
    if (j1 < 0 || vf >= v1) continue;  // the fallback is worth at least every column (prices only rise)
    v2 = std::max(v2, vf);
    ++out.bids;
    price[static_cast<size_t>(s1)] += v1 - v2 + epsilon;
    const int prev = holder[static_cast<size_t>(s1)];
    holder[static_cast<size_t>(s1)] = i;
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
