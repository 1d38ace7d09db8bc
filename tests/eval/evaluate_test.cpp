// Tests of common/eval/evaluate.h: C of equation (1), the counts, d_g, vertex maps.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "eval/evaluate.h"

namespace {

// S: a path of 11 vertices at x = 0..10 (geodesic distance |x_u - x_v|, d_g = 10).
pfc::DistanceField line_field(int n) {
  return [n](int s) {
    std::vector<double> d(n);
    for (int v = 0; v < n; ++v) d[v] = std::abs(v - s);
    return d;
  };
}

// The left/right mirror of the path: v <-> 10 - v.
std::vector<int> mirror(int n) {
  std::vector<int> sym(n);
  for (int v = 0; v < n; ++v) sym[v] = n - 1 - v;
  return sym;
}

}  // namespace

TEST_CASE("evaluation: C is 0 for the identity map", "[evaluation]") {
  const auto field = line_field(11);
  const pfc::Evaluation ev =
      pfc::evaluate_correspondences({{0, 0}, {3, 3}, {7, 7}, {10, 10}}, {}, mirror(11), 10.0, field);
  CHECK(ev.C == 0.0);
  CHECK(ev.n_correspondences == 4);
  CHECK(ev.n_correct == 4);
  CHECK(ev.n_symmetric == 0);
  CHECK(ev.n_mismatch == 0);
  CHECK(ev.geodesic_diameter == 10.0);
}

TEST_CASE("evaluation: C equals its definition on a hand-computed case", "[evaluation]") {
  const auto field = line_field(11);
  // (0,0): c'=0, g'=0, c''=10, g''=10 -> correct
  // (2,8): c'=8, g'=6, c''=2, g''=0   -> symmetric
  // (5,7): c'=7, g'=2, c''=3, g''=2   -> mismatch (close = 0.05 * 10 = 0.5)
  // sums: 8 (truth) and 12 (symmetric); C = 8 / (3 * 10)
  const pfc::Evaluation ev =
      pfc::evaluate_correspondences({{0, 0}, {2, 8}, {5, 7}}, {}, mirror(11), 10.0, field);
  CHECK(ev.C == Approx(8.0 / 30));
  CHECK(ev.C_truth == Approx(8.0 / 30));
  CHECK(ev.C_symmetric == Approx(12.0 / 30));
  CHECK(ev.n_correct == 1);
  CHECK(ev.n_symmetric == 1);
  CHECK(ev.n_mismatch == 1);
  REQUIRE(ev.pairs.size() == 3);
  CHECK(ev.pairs[1].truth == 8);
  CHECK(ev.pairs[1].symmetric == 2);
  CHECK(ev.pairs[1].g_truth == 6.0);
  CHECK(ev.pairs[1].g_symmetric == 0.0);
  CHECK(ev.pairs[1].cls == pfc::PairClass::Symmetric);
  CHECK(ev.pairs[2].cls == pfc::PairClass::Mismatch);

  // Without a symmetric map: C = 8/30 and the symmetric pair is a mismatch.
  const pfc::Evaluation plain =
      pfc::evaluate_correspondences({{0, 0}, {2, 8}, {5, 7}}, {}, {}, 10.0, field);
  CHECK(plain.C == Approx(8.0 / 30));
  CHECK(plain.n_symmetric == 0);
  CHECK(plain.n_mismatch == 2);
}

TEST_CASE("evaluation: the symmetric sum wins for a mirrored map", "[evaluation]") {
  const auto field = line_field(11);
  // Everything mapped to the mirror: sum g' = 8 + 6 + 0, sum g'' = 0 -> C = 0.
  const pfc::Evaluation ev =
      pfc::evaluate_correspondences({{1, 9}, {2, 8}, {5, 5}}, {}, mirror(11), 10.0, field);
  CHECK(ev.C == 0.0);
  CHECK(ev.C_truth == Approx(14.0 / 30));
  CHECK(ev.n_correct == 1);    // (5,5): the middle is its own mirror
  CHECK(ev.n_symmetric == 2);
  CHECK(ev.n_mismatch == 0);
}

TEST_CASE("evaluation: a truth map, with vertices without truth left out", "[evaluation]") {
  const auto field = line_field(11);
  // S̃ has 4 vertices: 0 -> 10, 1 -> 9, 2 -> none, 3 -> 4.
  const std::vector<int> truth = {10, 9, -1, 4};
  const pfc::Evaluation ev =
      pfc::evaluate_correspondences({{10, 0}, {8, 1}, {3, 2}, {4, 3}}, truth, {}, 10.0, field);
  CHECK(ev.n_no_truth == 1);
  CHECK(ev.n_correspondences == 3);
  CHECK(ev.pairs[2].cls == pfc::PairClass::NoTruth);
  CHECK(ev.C == Approx(1.0 / 30));  // g = 0, 1, 0
  CHECK(ev.n_correct == 2);
  CHECK(ev.n_mismatch == 1);
  CHECK_THROWS_AS(pfc::evaluate_correspondences({{0, 7}}, truth, {}, 10.0, field), pfc::Error);
}

TEST_CASE("evaluation: farthest-point sweeps find the diameter of a path", "[evaluation]") {
  pfc::DiameterParams params;
  params.start = 4;
  const pfc::DiameterEstimate est = pfc::estimate_geodesic_diameter(line_field(11), params);
  CHECK(est.diameter == 10.0);
  CHECK(std::min(est.end_a, est.end_b) == 0);
  CHECK(std::max(est.end_a, est.end_b) == 10);
  CHECK(est.sweeps == 3);  // from 4 to 10, from 10 to 0, from 0: no increase
}

TEST_CASE("evaluation: vertex map files", "[evaluation]") {
  const std::string path = "evaluation_test_map.txt";
  {
    std::ofstream out(path);
    out << "# a comment\n2\n-1\n0\n\n";
  }
  CHECK(pfc::read_vertex_map(path, 3, 3) == std::vector<int>{2, -1, 0});
  CHECK_THROWS_AS(pfc::read_vertex_map(path, 4, 3), pfc::Error);
  CHECK_THROWS_AS(pfc::read_vertex_map(path, 3, 2), pfc::Error);
  std::remove(path.c_str());
  CHECK_THROWS_AS(pfc::read_vertex_map("/nonexistent/map.txt", 3, 3), pfc::Error);
}

TEST_CASE("evaluation: d_g estimated alongside the pairs gives the same result on any thread count",
          "[evaluation]") {
  const auto field = line_field(11);
  const pfc::TargetDistances to_targets = [&](int s, const std::vector<int>& targets) {
    const std::vector<double> d = field(s);
    std::vector<double> out;
    for (int t : targets) out.push_back(d[t]);
    return out;
  };
  const std::vector<std::pair<int, int>> pairs = {{0, 0}, {2, 8}, {5, 7}, {9, 9}};
  pfc::DiameterParams dp;
  dp.start = 4;
  const pfc::Evaluation ref = pfc::evaluate_correspondences(pairs, {}, mirror(11), 10.0, field);
  for (int threads : {1, 2, 5}) {
    pfc::EvaluationParams params;
    params.threads = threads;
    pfc::DiameterEstimate est;
    const pfc::Evaluation ev =
        pfc::evaluate_correspondences(pairs, {}, mirror(11), field, dp, to_targets, params, est);
    CHECK(est.diameter == 10.0);
    CHECK(est.sweeps == 3);
    CHECK(ev.C == ref.C);
    CHECK(ev.C_symmetric == ref.C_symmetric);
    CHECK(ev.n_correct == ref.n_correct);
    CHECK(ev.n_symmetric == ref.n_symmetric);
    REQUIRE(ev.pairs.size() == ref.pairs.size());
    for (size_t i = 0; i < ev.pairs.size(); ++i) {
      CHECK(ev.pairs[i].g_truth == ref.pairs[i].g_truth);
      CHECK(ev.pairs[i].g_symmetric == ref.pairs[i].g_symmetric);
    }
  }
  // A field that reaches nothing: no diameter, one clear error.
  const pfc::DistanceField nothing = [](int) { return std::vector<double>(11, std::numeric_limits<double>::infinity()); };
  pfc::DiameterEstimate est;
  CHECK_THROWS_AS(pfc::evaluate_correspondences(pairs, {}, {}, nothing, dp, to_targets, {}, est), pfc::Error);
}
