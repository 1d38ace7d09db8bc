// Tests of dense/assignment.h: the sparse auction against the Hungarian
// algorithm (matching/hungarian.h) on dense problems, crowding, more rows
// than columns, bad input.
#include <limits>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "dense/assignment.h"
#include "matching/hungarian.h"

namespace {

pfc::SparseCosts dense_costs(const Eigen::MatrixXd& c) {
  pfc::SparseCosts s;
  for (Eigen::Index i = 0; i < c.rows(); ++i) {
    for (Eigen::Index j = 0; j < c.cols(); ++j) {
      s.col.push_back(static_cast<int>(j));
      s.cost.push_back(c(i, j));
    }
    s.start.push_back(static_cast<int>(s.col.size()));
  }
  return s;
}

}  // namespace

TEST_CASE("sparse assignment: reaches the Hungarian optimum on dense random problems", "[assignment]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 5 + trial;
    Eigen::MatrixXd c(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) c(i, j) = u(rng);
    const double eps = 1e-6;
    const pfc::SparseAssignment got =
        pfc::solve_sparse_assignment(dense_costs(c), n, std::vector<double>(static_cast<size_t>(n), 1e3), eps);
    const pfc::Assignment best = pfc::solve_assignment(c);
    REQUIRE(got.n_fallback == 0);
    std::vector<char> used(static_cast<size_t>(n), 0);
    for (int j : got.row_to_col) {
      REQUIRE(j >= 0);
      CHECK(!used[static_cast<size_t>(j)]);
      used[static_cast<size_t>(j)] = 1;
    }
    CHECK(got.cost <= best.cost + n * eps + 1e-9);
    CHECK(got.cost >= best.cost - 1e-9);
  }
}

TEST_CASE("sparse assignment: crowded rows spread over distinct columns", "[assignment]") {
  // Three rows nearest to column 0; each may take columns 0, 1, 2 at rising cost.
  pfc::SparseCosts s;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      s.col.push_back(j);
      s.cost.push_back(j * (1.0 + 0.1 * i));
    }
    s.start.push_back(static_cast<int>(s.col.size()));
  }
  const pfc::SparseAssignment got = pfc::solve_sparse_assignment(s, 3, {10, 10, 10}, 1e-6);
  // Least total cost: the row whose costs rise fastest keeps column 0.
  CHECK(got.row_to_col == std::vector<int>{2, 1, 0});
  CHECK(got.n_fallback == 0);
}

TEST_CASE("sparse assignment: rows beyond the columns take their fallback", "[assignment]") {
  // Four rows, two columns; fallbacks cost 5, 1, 5, 5: row 1 gives its column up first.
  Eigen::MatrixXd c(4, 2);
  c << 0, 1,
       0, 1,
       1, 0,
       2, 3;
  const pfc::SparseAssignment got = pfc::solve_sparse_assignment(dense_costs(c), 2, {5, 1, 5, 5}, 1e-6);
  CHECK(got.n_fallback == 2);
  // Rows 0 and 2 keep their cheap columns; rows 1 and 3 fall back (1 + 5 < any other split).
  CHECK(got.row_to_col == std::vector<int>{0, -1, 1, -1});
  CHECK(got.cost == Approx(0 + 1 + 0 + 5));
  // A fallback cheaper than every column is taken at once.
  const pfc::SparseAssignment cheap = pfc::solve_sparse_assignment(dense_costs(c), 2, {-1, -1, -1, -1}, 1e-6);
  CHECK(cheap.n_fallback == 4);
  CHECK(cheap.bids == 0);
}

TEST_CASE("sparse assignment: refuses malformed input", "[assignment]") {
  pfc::SparseCosts s;
  s.col = {0, 3};
  s.cost = {1, 1};
  s.start = {0, 2};
  CHECK_THROWS_AS(pfc::solve_sparse_assignment(s, 2, {1}, 1e-3), pfc::Error);  // column out of range
  s.col = {0, 1};
  CHECK_THROWS_AS(pfc::solve_sparse_assignment(s, 2, {1, 1}, 1e-3), pfc::Error);  // one fallback per row
  CHECK_THROWS_AS(pfc::solve_sparse_assignment(s, 2, {1}, 0), pfc::Error);
  s.cost = {1, std::numeric_limits<double>::quiet_NaN()};
  CHECK_THROWS_AS(pfc::solve_sparse_assignment(s, 2, {1}, 1e-3), pfc::Error);
  s.cost = {1, 1};
  CHECK(pfc::solve_sparse_assignment(s, 2, {1}, 1e-3).row_to_col.size() == 1);
}
