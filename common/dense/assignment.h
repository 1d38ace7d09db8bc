#pragma once
// A minimum-cost assignment on a sparse cost graph: each row takes one of its
// candidate columns, column j at most capacity[j] rows (1 when `capacity` is
// empty), or the row takes its fallback instead (shared by any number of
// rows, a cost of its own).
// Bertsekas' forward auction: rows bid for their best column, a column's
// price (from 0) rises by the bidder's margin over its second best option
// plus epsilon, and the outbid row bids again. The total cost is within
// n_rows x epsilon of the optimum. One phase: epsilon-scaling, which keeps
// the prices of a coarse phase, overprices the columns against the fallbacks
// of a problem with more rows than columns. matching/hungarian.h solves the
// dense problems of Σ1; this one serves the dense map's vertices (up to
// millions of rows, 3–20 candidates each).
#include <vector>

namespace pfc {

// The candidates of every row, compressed: row i's are entries
// start[i] .. start[i + 1] - 1 of `col` and `cost` (start has n_rows + 1 entries).
struct SparseCosts {
  std::vector<int> start{0};
  std::vector<int> col;
  std::vector<double> cost;
  int rows() const { return static_cast<int>(start.size()) - 1; }
};

struct SparseAssignment {
  std::vector<int> row_to_col;  // n_rows: the column taken, -1 = the row's fallback
  int n_fallback = 0;           // rows on their fallback
  long long bids = 0;           // bids made (the work done)
  double cost = 0;              // total cost, fallbacks included
};

// Throws pfc::Error on a column out of [0, n_cols), a non-finite cost,
// epsilon <= 0, fallback_cost or capacity of the wrong size, a capacity < 1.
// Deterministic.
SparseAssignment solve_sparse_assignment(const SparseCosts& costs, int n_cols,
                                         const std::vector<double>& fallback_cost, double epsilon,
                                         const std::vector<int>& capacity = {});

}  // namespace pfc
