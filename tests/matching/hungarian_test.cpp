// Tests of matching/hungarian.h beyond solve_assignment (whose tests are in
// assign_test.cpp, from before the split): best_partners.
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "matching/hungarian.h"

namespace {
using Entries = std::vector<std::pair<int, int>>;
}

TEST_CASE("hungarian: best_partners takes each row's and column's k cheapest finite entries",
          "[hungarian]") {
  const double F = pfc::kForbidden;
  Eigen::MatrixXd cost(3, 4);
  cost << 0.1, F, 0.3, 0.2,
          F, F, F, 0.5,
          0.4, 0.2, F, 0.9;
  // Rows: 0 -> 0, 3; 1 -> 3 (its only finite entry); 2 -> 1, 0.
  // Columns: 0 -> 0, 2; 1 -> 2 (only one); 2 -> 0 (only one); 3 -> 0, 1.
  CHECK(pfc::best_partners(cost, 2) == Entries{{0, 0}, {0, 2}, {0, 3}, {1, 3}, {2, 0}, {2, 1}});
  // k = 1: the row minima and the column minima; a forbidden entry never counts.
  CHECK(pfc::best_partners(cost, 1) == Entries{{0, 0}, {0, 2}, {0, 3}, {1, 3}, {2, 1}});
  // k larger than a line: all its finite entries, nothing forbidden.
  CHECK(pfc::best_partners(cost, 10).size() == 7);
  CHECK(pfc::best_partners(cost, 0).empty());
  CHECK(pfc::best_partners(Eigen::MatrixXd(0, 3), 2).empty());
}

TEST_CASE("hungarian: best_partners breaks ties by the lower index", "[hungarian]") {
  Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(1, 3, 0.5);
  // The row's one cheapest is column 0; each column's is row 0 (the only row).
  CHECK(pfc::best_partners(cost, 1) == Entries{{0, 0}, {0, 1}, {0, 2}});
  Eigen::MatrixXd tall = Eigen::MatrixXd::Constant(3, 1, 0.5);
  CHECK(pfc::best_partners(tall, 1) == Entries{{0, 0}, {1, 0}, {2, 0}});
  tall(0, 0) = pfc::kForbidden;
  CHECK(pfc::best_partners(tall, 1) == Entries{{1, 0}, {2, 0}});
}
