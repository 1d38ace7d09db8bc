// Tests of common/matching/assign.h: the assignment solver against brute force, and Σ1.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "matching/assign.h"

namespace {

// The least cost over all injections of the smaller side into the larger.
double brute_force(const Eigen::MatrixXd& cost) {
  const bool transpose = cost.rows() > cost.cols();
  const Eigen::MatrixXd a = transpose ? Eigen::MatrixXd(cost.transpose()) : cost;
  std::vector<int> perm(a.cols());
  std::iota(perm.begin(), perm.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    double sum = 0;
    for (Eigen::Index i = 0; i < a.rows(); ++i) sum += a(i, perm[i]);
    best = std::min(best, sum);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

// Checks that `as` is a valid injection covering the smaller side and returns its cost.
double checked_cost(const Eigen::MatrixXd& cost, const pfc::Assignment& as) {
  REQUIRE(as.row_to_col.size() == static_cast<size_t>(cost.rows()));
  REQUIRE(as.col_to_row.size() == static_cast<size_t>(cost.cols()));
  int assigned = 0;
  double sum = 0;
  for (int i = 0; i < cost.rows(); ++i) {
    const int j = as.row_to_col[i];
    if (j < 0) continue;
    REQUIRE(j < cost.cols());
    REQUIRE(as.col_to_row[j] == i);
    sum += cost(i, j);
    ++assigned;
  }
  int assigned_cols = 0;
  for (int j = 0; j < cost.cols(); ++j) assigned_cols += as.col_to_row[j] >= 0;
  CHECK(assigned == std::min(cost.rows(), cost.cols()));
  CHECK(assigned_cols == assigned);
  CHECK(as.cost == Approx(sum).margin(1e-12));
  return sum;
}

}  // namespace

TEST_CASE("hungarian: equals brute force on random matrices", "[hungarian]") {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> uni(0.0, 10.0);
  std::uniform_int_distribution<int> small(0, 3);
  for (int rows = 1; rows <= 7; ++rows)
    for (int cols = 1; cols <= 7; ++cols)
      for (int trial = 0; trial < 4; ++trial) {
        Eigen::MatrixXd cost(rows, cols);
        for (int i = 0; i < rows; ++i)
          for (int j = 0; j < cols; ++j)
            // trial 3: small integers, so many ties
            cost(i, j) = trial == 3 ? small(rng) : uni(rng) - (trial == 2 ? 5.0 : 0.0);
        INFO("rows " << rows << " cols " << cols << " trial " << trial);
        const pfc::Assignment as = pfc::solve_assignment(cost);
        CHECK(checked_cost(cost, as) == Approx(brute_force(cost)).margin(1e-9));
      }
}

TEST_CASE("hungarian: known 3x3 optimum", "[hungarian]") {
  Eigen::MatrixXd cost(3, 3);
  cost << 4, 1, 3,
          2, 0, 5,
          3, 2, 2;
  const pfc::Assignment as = pfc::solve_assignment(cost);
  CHECK(as.cost == Approx(5.0));
  CHECK(as.row_to_col == std::vector<int>{1, 0, 2});
}

TEST_CASE("hungarian: forbidden entries are avoided, or left unassigned", "[hungarian]") {
  const double F = pfc::kForbidden;
  Eigen::MatrixXd cost(3, 3);
  // The cheapest entries are forbidden-free only along the anti-diagonal.
  cost << F, 0.1, 9,
          F, F, 0.5,
          7, F, F;
  pfc::Assignment as = pfc::solve_assignment(cost);
  CHECK(as.row_to_col == std::vector<int>{1, 2, 0});
  CHECK(as.cost == Approx(7.6));

  // Row 1 can only take column 0, as can row 0: one of them stays unassigned.
  Eigen::MatrixXd c2(2, 2);
  c2 << 1, F,
        2, F;
  as = pfc::solve_assignment(c2);
  CHECK(as.row_to_col == std::vector<int>{0, -1});
  CHECK(as.col_to_row == std::vector<int>{0, -1});
  CHECK(as.cost == Approx(1.0));

  Eigen::MatrixXd nan(1, 1);
  nan << std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(pfc::solve_assignment(nan), pfc::Error);
  CHECK(pfc::solve_assignment(Eigen::MatrixXd(0, 4)).col_to_row == std::vector<int>(4, -1));
}

TEST_CASE("hungarian: dissimilarity is the mean absolute difference", "[hungarian]") {
  CHECK(pfc::dissimilarity({0.1, 0.5, 1.0}, {0.2, 0.5, 0.7}) == Approx(0.4 / 3));
  CHECK(pfc::dissimilarity({0.3, 0.3}, {0.3, 0.3}) == 0.0);
  CHECK_THROWS_AS(pfc::dissimilarity({0.1}, {0.1, 0.2}), pfc::Error);
}

TEST_CASE("hungarian: assign_features keeps types apart unless mixed allowed", "[hungarian]") {
  pfc::Descriptors a, b;
  using T = pfc::FeatureType;
  a.side.features = {{10, T::Min, 0, 1}, {11, T::Max, 0, 1}, {12, T::Max, 0, 1}};
  b.side.features = {{20, T::Max, 0, 1}, {21, T::Min, 0, 1}};
  // a0 (min) resembles b0 (max) most; a1 (max) resembles b1 (min) most.
  a.vectors = {{0.9, 0.9}, {0.1, 0.1}, {0.5, 0.6}};
  b.vectors = {{0.9, 0.8}, {0.1, 0.2}};
  pfc::AssignParams paper;
  paper.dissimilarity = pfc::Dissimilarity::Vectors;
  std::vector<pfc::MatchPair> pairs = pfc::assign_features(a, b, paper);
  REQUIRE(pairs.size() == 2);
  CHECK(pairs[0].pair.a == 0);
  CHECK(pairs[0].pair.b == 1);  // min with min
  CHECK(pairs[0].cost == Approx(0.75));
  CHECK(pairs[1].pair.b == 0);  // a max with the only max of b: the closer of a1, a2
  CHECK(pairs[1].pair.a == 2);
  pfc::AssignParams mixed = paper;
  mixed.allow_mixed_types = true;
  pairs = pfc::assign_features(a, b, mixed);
  REQUIRE(pairs.size() == 2);
  CHECK(pairs[0].pair.a == 0);
  CHECK(pairs[0].pair.b == 0);
  CHECK(pairs[1].pair.a == 1);
  CHECK(pairs[1].pair.b == 1);
}

namespace {

// The sorted feature vector (f = 1/(1 + g/s), non-decreasing) of a point
// whose samples lie at the geodesic distances `g`.
std::vector<double> vector_of(std::vector<double> g, double s) {
  std::vector<double> f;
  for (double d : g) f.push_back(std::isinf(d) ? 0.0 : 1.0 / (1.0 + d / s));
  std::sort(f.begin(), f.end());
  return f;
}

}  // namespace

TEST_CASE("hungarian: the area function counts the samples within each radius", "[hungarian]") {
  // s = 2, R = 4: each sample stands for s^2 / R = 1 unit of area.
  const std::vector<double> f = vector_of({0.5, 1.0, 1.0, 3.0}, 2.0);
  const std::vector<double> a = pfc::area_function(f, 2.0, 2.0, 4);  // r = 0.5, 1, 1.5, 2
  REQUIRE(a.size() == 4);
  CHECK(a[0] == Approx(1.0));
  CHECK(a[1] == Approx(3.0));
  CHECK(a[2] == Approx(3.0));
  CHECK(a[3] == Approx(3.0));
  // An unreachable sample (f = 0) never counts; nor does one beyond r0.
  CHECK(pfc::area_function({0.0, 0.0, 1.0 / 1.25}, 1.0, 1.0, 1)[0] == Approx(1.0 / 3));
  CHECK(pfc::area_function(vector_of({5.0}, 1.0), 1.0, 1.0, 2) == std::vector<double>{0.0, 0.0});
  CHECK_THROWS_AS(pfc::area_function(f, 0.0, 1.0, 4), pfc::Error);
  CHECK_THROWS_AS(pfc::area_function(f, 2.0, 0.0, 4), pfc::Error);
  CHECK_THROWS_AS(pfc::area_function(f, 2.0, 1.0, 0), pfc::Error);
  CHECK_THROWS_AS(pfc::area_function({}, 2.0, 1.0, 4), pfc::Error);
  CHECK(pfc::parse_dissimilarity("area") == pfc::Dissimilarity::Area);
  CHECK(pfc::to_string(pfc::parse_dissimilarity("vectors")) == "vectors");
  CHECK_THROWS_AS(pfc::parse_dissimilarity("euclid"), pfc::Error);
}

TEST_CASE("hungarian: the area dissimilarity ignores what a part lacks beyond the radius", "[hungarian]") {
  // The whole surface: area 400 (s = 20), R = 200 samples. Point x sees
  // samples spread evenly in area within distance 10 (the part of the
  // surface it keeps after a cut 10 away) and the rest 10-40 away.
  // The part: area 200 (s = sqrt(200)), the same R = 200 samples over half
  // the area, so twice as many within each radius below 10, none beyond.
  const double s_whole = 20, s_part = std::sqrt(200.0);
  std::vector<double> whole, part, other;
  for (int k = 0; k < 200; ++k) {
    // Evenly in area: the k-th nearest of 25 samples within 10 at 10 sqrt(k / 25).
    whole.push_back(k < 25 ? 10 * std::sqrt((k + 0.5) / 25) : 10 + 30 * (k - 25 + 0.5) / 175);
    // The part: 50 samples within 10 (two per sample of the whole), the rest
    // just beyond, before the cut.
    part.push_back(k < 50 ? 10 * std::sqrt((k / 2 + 0.5) / 25) : 10 + 0.02 * (k - 50));
    other.push_back(4 + 36 * (k + 0.5) / 200);  // a point with no sample within 4
  }
  pfc::Descriptors a, b;
  using T = pfc::FeatureType;
  a.side.features = {{1, T::Max, 0, 1}, {2, T::Max, 0, 1}};
  a.side.scale = s_whole;
  a.vectors = {vector_of(whole, s_whole), vector_of(other, s_whole)};
  b.side.features = {{3, T::Max, 0, 1}};
  b.side.scale = s_part;
  b.vectors = {vector_of(part, s_part)};
  pfc::AssignParams area;
  area.dissimilarity = pfc::Dissimilarity::Area;
  area.area_radius = 0.45;  // r0 = 9 < 10, the cut's distance
  const Eigen::MatrixXd psi = pfc::psi_matrix(a, b, area);
  REQUIRE(psi.rows() == 2);
  REQUIRE(psi.cols() == 1);
  CHECK(psi(0, 0) < 0.03);           // the same point on the whole and on the part
  CHECK(psi(1, 0) > 0.01);           // another point
  CHECK(psi(1, 0) > 10 * psi(0, 0));
  // The paper's Ψ, over the whole vectors, cannot tell the two apart: the
  // part lacks the far samples of the whole (here 0.089 against 0.090).
  pfc::AssignParams paper;
  paper.dissimilarity = pfc::Dissimilarity::Vectors;
  const Eigen::MatrixXd psi_paper = pfc::psi_matrix(a, b, paper);
  CHECK(psi_paper(0, 0) > 0.9 * psi_paper(1, 0));
  CHECK(psi_paper(0, 0) > 0.05);
  const std::vector<pfc::MatchPair> pairs = pfc::assign_features(a, b, area);
  REQUIRE(pairs.size() == 1);
  CHECK(pairs[0].pair.a == 0);
  CHECK(pairs[0].cost == Approx(psi(0, 0)));
  area.area_radius = 0;
  CHECK_THROWS_AS(pfc::psi_matrix(a, b, area), pfc::Error);
}
