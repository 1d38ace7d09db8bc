#pragma once
// Problems on a cost matrix (n_rows x n_cols, finite entries or kForbidden):
// the minimum-cost assignment (Hungarian algorithm, Kuhn–Munkres with
// potentials, O(n^2 m) for n <= m) and each row's and column's k cheapest
// entries. Used by Σ1 (matching/assign.h) and the completion (matching/complete.h).
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace pfc {

// A cost that forbids an entry of an assignment problem.
constexpr double kForbidden = std::numeric_limits<double>::infinity();

// The result of an assignment problem on an n_rows x n_cols cost matrix.
struct Assignment {
  std::vector<int> row_to_col;  // n_rows entries: 0-based column of each row, -1 if unassigned
  std::vector<int> col_to_row;  // n_cols entries: 0-based row of each column, -1 if unassigned
  double cost = 0;              // sum of the costs of the assigned entries
};

// Minimum-cost assignment of the rectangular `cost` (n_rows x n_cols, finite
// entries or kForbidden): every row of the smaller side is assigned to a
// distinct row/column of the other. Forbidden entries are replaced internally by
// a cost larger than any sum of finite ones, so the result first minimizes the
// number of forbidden entries used, then the total finite cost; rows/columns
// that could only take a forbidden entry are reported unassigned (-1).
// Deterministic. Throws pfc::Error on NaN or -inf entries.
Assignment solve_assignment(const Eigen::MatrixXd& cost);

// Each point's k best partners, both ways: the entries (row, col) of `cost`
// that are among the k cheapest finite entries of their row or among the k
// cheapest finite entries of their column (ties: lower index first).
// Non-finite entries (kForbidden, NaN) are never taken and do not count
// towards k, so a row or column gets k entries, or all its finite ones
// when it has fewer. Sorted by (row, col), no repeats; empty for k <= 0.
std::vector<std::pair<int, int>> best_partners(const Eigen::MatrixXd& cost, int k);

}  // namespace pfc
