// Tests of common/matching/complete.h: Σ3 adds only symmetric nearest neighbours
// that respect tau with all of Σ2 and with one another.
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <random>

#include <catch2/catch.hpp>

#include "matching/complete.h"
#include "core/error.h"
#include "matching/kernel.h"

namespace {

using T = pfc::FeatureType;

Eigen::MatrixXd random_metric_like(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> uni(1.0, 3.0);
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) g(i, j) = g(j, i) = uni(rng);
  return g;
}

// Points on a line at `x` (distances |x_i - x_j|).
Eigen::MatrixXd line_distances(const std::vector<double>& x) {
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd g(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) g(i, j) = std::abs(x[i] - x[j]);
  return g;
}

}  // namespace

TEST_CASE("completion: never adds a pair that violates tau", "[completion]") {
  std::mt19937 rng(99);
  int total_added = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int na = 14, nb = 12;
    const Eigen::MatrixXd ga = random_metric_like(na, rng);
    // S̃ close to S on the shared points, so that candidates exist.
    Eigen::MatrixXd gb = ga.topLeftCorner(nb, nb);
    std::uniform_real_distribution<double> noise(0.8, 1.25);
    for (int i = 0; i < nb; ++i)
      for (int j = i + 1; j < nb; ++j) gb(i, j) = gb(j, i) = gb(i, j) * noise(rng);
    std::vector<T> ta(na), tb(nb);
    for (int i = 0; i < na; ++i) ta[i] = (i % 3 == 0) ? T::Max : T::Min;
    for (int i = 0; i < nb; ++i) tb[i] = (i % 3 == 0) ? T::Max : T::Min;
    std::vector<pfc::FeaturePair> sigma2;
    for (int k = 0; k < 4; ++k) sigma2.push_back({k, k});
    pfc::CompletionParams params;
    params.tau = 0.6 + 0.005 * trial;
    params.allow_mixed_types = trial % 2 == 1;
    const auto added =
        pfc::complete_correspondences(sigma2, ga, gb, ta, tb, 2.0, 2.1, params);
    total_added += static_cast<int>(added.size());
    std::vector<pfc::FeaturePair> all = sigma2;
    for (const auto& c : added) {
      INFO("trial " << trial << " pair " << c.pair.a << "," << c.pair.b);
      for (const pfc::FeaturePair& p : all) {
        CHECK(p.a != c.pair.a);
        CHECK(p.b != c.pair.b);
        CHECK(pfc::pair_consistency(ga(c.pair.a, p.a), gb(c.pair.b, p.b)) >= params.tau);
      }
      if (!params.allow_mixed_types) CHECK(ta[c.pair.a] == tb[c.pair.b]);
      all.push_back(c.pair);
    }
  }
  CHECK(total_added > 0);  // the test exercised additions at all
}

TEST_CASE("completion: a symmetric nearest neighbour breaking tau is refused", "[completion]") {
  // Σ2: three anchors at 0, 10, 20 on both lines. The single rejected point
  // is at 5 on S and at 4 on S̃: ratios 4/5 (to 0), 5/6 (to 10), 15/16 (to 20).
  const Eigen::MatrixXd ga = line_distances({0, 10, 20, 5});
  const Eigen::MatrixXd gb = line_distances({0, 10, 20, 4});
  const std::vector<T> types(4, T::Min);
  const std::vector<pfc::FeaturePair> sigma2 = {{0, 0}, {1, 1}, {2, 2}};
  pfc::CompletionParams params;
  params.tau = 0.75;  // 0.8 >= 0.75: added
  auto added = pfc::complete_correspondences(sigma2, ga, gb, types, types, 1.0, 1.0, params);
  REQUIRE(added.size() == 1);
  CHECK(added[0].pair.a == 3);
  CHECK(added[0].pair.b == 3);
  // Ψ: mean |1/(1+5) - 1/(1+4)|, |1/6 - 1/7|, |1/16 - 1/17| over 3 entries.
  CHECK(added[0].cost ==
        Approx((1.0 / 5 - 1.0 / 6 + 1.0 / 6 - 1.0 / 7 + 1.0 / 16 - 1.0 / 17) / 3));
  params.tau = 0.81;  // 0.8 < 0.81: refused although it is the only candidate
  added = pfc::complete_correspondences(sigma2, ga, gb, types, types, 1.0, 1.0, params);
  CHECK(added.empty());
}

TEST_CASE("completion: adds the true partners of rejected points on a line", "[completion]") {
  // Anchors 0, 30, 100; rejected points at 12, 55, 80 on S, slightly moved on
  // S̃ and listed in another order; S̃ also has a distractor of the other type.
  const Eigen::MatrixXd ga = line_distances({0, 30, 100, 12, 55, 80});
  const Eigen::MatrixXd gb = line_distances({0, 30, 100, 81, 13, 54, 56});
  const std::vector<T> ta = {T::Min, T::Min, T::Max, T::Min, T::Max, T::Min};
  const std::vector<T> tb = {T::Min, T::Min, T::Max, T::Min, T::Min, T::Max, T::Min};
  const std::vector<pfc::FeaturePair> sigma2 = {{0, 0}, {1, 1}, {2, 2}};
  pfc::CompletionParams params;
  params.tau = 0.8;
  const auto added = pfc::complete_correspondences(sigma2, ga, gb, ta, tb, 10.0, 10.0, params);
  std::vector<std::pair<int, int>> got;
  for (const auto& c : added) got.emplace_back(c.pair.a, c.pair.b);
  std::sort(got.begin(), got.end());
  CHECK(got == std::vector<std::pair<int, int>>{{3, 4}, {4, 5}, {5, 3}});
  // Mixed types allowed: 55 (max) and 56 (min) are symmetric nearest
  // neighbours under Ψ (56 is slightly nearer in Ψ than 54).
  params.allow_mixed_types = true;
  got.clear();
  for (const auto& c : pfc::complete_correspondences(sigma2, ga, gb, ta, tb, 10.0, 10.0, params))
    got.emplace_back(c.pair.a, c.pair.b);
  std::sort(got.begin(), got.end());
  CHECK(got == std::vector<std::pair<int, int>>{{3, 4}, {4, 6}, {5, 3}});
}

TEST_CASE("completion: empty Σ2 adds nothing; bad params refused", "[completion]") {
  const Eigen::MatrixXd g = line_distances({0, 1});
  const std::vector<T> types(2, T::Min);
  CHECK(pfc::complete_correspondences({}, g, g, types, types, 1.0, 1.0).empty());
  pfc::CompletionParams bad;
  bad.tau = 0;
  CHECK_THROWS_AS(pfc::complete_correspondences({{0, 0}}, g, g, types, types, 1.0, 1.0, bad),
                  pfc::Error);
  CHECK_THROWS_AS(pfc::complete_correspondences({{0, 0}}, g, g, types, types, 0.0, 1.0),
                  pfc::Error);
}

TEST_CASE("completion: further rounds match points the first step cannot place", "[completion]") {
  // One anchor at 0; rejected points 10, 11 on S and 10.6, 11.2 on S̃. From
  // the anchor alone, 10.6 is nearest to 11, so 10 and 10.6 are no symmetric
  // nearest neighbours and the paper's step adds (11, 11.2) only. A further
  // round anchors on that pair too and places 10 at 10.6.
  const Eigen::MatrixXd ga = line_distances({0, 10, 11});
  const Eigen::MatrixXd gb = line_distances({0, 10.6, 11.2});
  const std::vector<T> types(3, T::Min);
  const std::vector<pfc::FeaturePair> sigma2 = {{0, 0}};
  pfc::CompletionParams params;
  params.tau = 0.55;
  auto pairs_of = [&](const pfc::CompletionParams& p) {
    std::vector<std::pair<int, int>> got;
    for (const auto& c : pfc::complete_correspondences(sigma2, ga, gb, types, types, 10.0, 10.0, p))
      got.emplace_back(c.pair.a, c.pair.b);
    return got;
  };
  params.rounds = 0;
  CHECK(pairs_of(params) == std::vector<std::pair<int, int>>{{2, 2}});
  params.rounds = 10;
  params.candidates = 3;
  CHECK(pairs_of(params) == std::vector<std::pair<int, int>>{{2, 2}, {1, 1}});
  params.candidates = 0;  // Hungarian rounds find it too
  CHECK(pairs_of(params) == std::vector<std::pair<int, int>>{{2, 2}, {1, 1}});
  params.tau = 0.9;  // ... but not against tau: 1 vs 0.6 between the two pairs
  CHECK(pairs_of(params) == std::vector<std::pair<int, int>>{{2, 2}});
  params.slack = -1;
  CHECK_THROWS_AS(pairs_of(params), pfc::Error);
}

namespace {

// Ten anchors on a line, 10 units apart (0 .. 90) on both sides, then `extra_a`
// and `extra_b`; all of one type; s = 1000, so a slack of 0.03 s (30 units)
// lets the tau test pass every pair here.
struct LineCase {
  Eigen::MatrixXd geo_a, geo_b;
  std::vector<T> types_a, types_b;
  std::vector<pfc::FeaturePair> anchors;
};

LineCase line_case(const std::vector<double>& extra_a, const std::vector<double>& extra_b) {
  std::vector<double> xa, xb;
  LineCase c;
  for (int i = 0; i < 10; ++i) {
    xa.push_back(10.0 * i);
    xb.push_back(10.0 * i);
    c.anchors.push_back({i, i});
  }
  xa.insert(xa.end(), extra_a.begin(), extra_a.end());
  xb.insert(xb.end(), extra_b.begin(), extra_b.end());
  c.geo_a = line_distances(xa);
  c.geo_b = line_distances(xb);
  c.types_a.assign(xa.size(), T::Max);
  c.types_b.assign(xb.size(), T::Max);
  return c;
}

std::vector<pfc::FeaturePair> added_pairs(const LineCase& c, bool confirm) {
  pfc::CompletionParams params;
  params.slack = 0.03;
  params.confirm = confirm;
  std::vector<pfc::FeaturePair> out;
  for (const pfc::CompletionPair& p :
       pfc::complete_correspondences(c.anchors, c.geo_a, c.geo_b, c.types_a, c.types_b, 1000, 1000, params))
    out.push_back(p.pair);
  return out;
}

bool has_pair(const std::vector<pfc::FeaturePair>& v, int a, int b) {
  return std::any_of(v.begin(), v.end(), [&](const pfc::FeaturePair& p) { return p.a == a && p.b == b; });
}

}  // namespace

TEST_CASE("completion: confirm refuses a point far from every kept pair", "[completion]") {
  // A consistent pair 410 units beyond the last anchor; the anchors lie 10 apart.
  const LineCase c = line_case({500}, {500});
  CHECK(has_pair(added_pairs(c, false), 10, 10));
  CHECK(added_pairs(c, true).empty());
  // Within the reach (5 units from an anchor on both sides) it is added.
  CHECK(has_pair(added_pairs(line_case({95}, {95}), true), 10, 10));
}

TEST_CASE("completion: confirm refuses a near miss that another point fits better", "[completion]") {
  // S: 45.5 (10) and 45 (11); S~: 45 (10) and 48 (11). Without the test the
  // slack lets 45.5 take the near miss 48 once 45 <-> 45 is added; with it
  // only the exact pair is added (45.5 fits 45 better than 48).
  const LineCase c = line_case({45.5, 45}, {45, 48});
  const std::vector<pfc::FeaturePair> plain = added_pairs(c, false), confirmed = added_pairs(c, true);
  CHECK(plain.size() == 2);
  CHECK(has_pair(plain, 11, 10));
  CHECK(has_pair(plain, 10, 11));
  REQUIRE(confirmed.size() == 1);
  CHECK(has_pair(confirmed, 11, 10));
}

TEST_CASE("pfc-complete: a result its verification cannot resolve says it is not verified", "[completion]") {
  // Twelve points in a plane, the same on both sides; Σ2 sends each point
  // to the next one's partner (every pair wrong), and the verification may
  // not go below 5 pairs: it stops there with the five still contradicting
  // each other.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(0.0, 10.0);
  const int n = 12;
  std::vector<std::array<double, 2>> at(n);
  for (auto& p : at) p = {uni(rng), uni(rng)};
  pfc::Matches m;
  m.stage = "sigma2";
  for (pfc::FeatureSide* side : {&m.a, &m.b}) {
    side->scale = 10;
    side->geodesics.resize(n, n);
    for (int i = 0; i < n; ++i) {
      side->features.push_back({i, T::Max, 0.0, 1.0});
      for (int j = 0; j < n; ++j) side->geodesics(i, j) = std::hypot(at[i][0] - at[j][0], at[i][1] - at[j][1]);
    }
  }
  auto sigma2 = [&](bool right) {
    pfc::Matches s = m;
    for (int i = 0; i < n; ++i) {
      pfc::MatchPair p;
      p.pair = {i, right ? i : (i + 1) % n};
      s.pairs.push_back(p);
    }
    return s;
  };
  pfc::CompleteStageParams params;
  params.tau = 0.75;
  params.verification.min_pairs = 5;
  params.orientation.enabled = false;
  params.observers.enabled = false;
  params.selection.extend = false;
  const pfc::Matches wrong = pfc::run_complete(sigma2(false), params);
  REQUIRE(wrong.summary["verification_floor"].get<bool>());
  REQUIRE(wrong.warnings.is_array());
  REQUIRE(wrong.warnings.size() == 1);
  const pfc::json& w = wrong.warnings[0];
  CHECK(w["code"] == "sigma3_unverified");
  CHECK(w["severity"] == "untrusted");
  CHECK(w["n_pairs"] == wrong.pairs.size());
  CHECK(w["min_pairs"] == 5);
  // The right Σ2 is verified: no warning (and the ones it came with stay).
  pfc::Matches right_in = sigma2(true);
  right_in.warnings = pfc::json::array({{{"code", "components_ignored"}, {"severity", "note"}, {"message", "x"}}});
  const pfc::Matches right = pfc::run_complete(right_in, params);
  CHECK_FALSE(right.summary["verification_floor"].get<bool>());
  REQUIRE(right.warnings.size() == 1);
  CHECK(right.warnings[0]["code"] == "components_ignored");
}
