// The choice among completed kernels (common/matching/selection.h).
#include <cmath>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "matching/complete.h"
#include "matching/selection.h"

namespace {

pfc::KernelOutcome outcome(size_t n, bool unverified = false) {
  pfc::KernelOutcome o;
  o.pairs.resize(n);
  o.unverified = unverified;
  return o;
}

std::vector<pfc::MatchPair> kernel(std::initializer_list<std::pair<int, int>> ab) {
  std::vector<pfc::MatchPair> k;
  for (auto [a, b] : ab) {
    pfc::MatchPair p;
    p.pair = {a, b};
    k.push_back(p);
  }
  return k;
}

}  // namespace

TEST_CASE("selection: the first outcome stays unless another has clearly more pairs", "[selection]") {
  CHECK(pfc::choose_outcome({}, 1.25) == -1);
  CHECK(pfc::choose_outcome({outcome(10)}, 1.25) == 0);
  // 12 is not more than 1.25 x 10; 13 is; then 16 is not more than 1.25 x 13.
  CHECK(pfc::choose_outcome({outcome(10), outcome(12)}, 1.25) == 0);
  CHECK(pfc::choose_outcome({outcome(10), outcome(13), outcome(16)}, 1.25) == 1);
  CHECK(pfc::choose_outcome({outcome(10), outcome(13), outcome(17)}, 1.25) == 2);
  // Margin 1: any larger set wins; equal sizes keep the earlier.
  CHECK(pfc::choose_outcome({outcome(10), outcome(11)}, 1.0) == 1);
  CHECK(pfc::choose_outcome({outcome(10), outcome(10)}, 1.0) == 0);
}

TEST_CASE("selection: a verified set replaces an unverified one of no more pairs", "[selection]") {
  CHECK(pfc::choose_outcome({outcome(4, true), outcome(4)}, 1.25) == 1);
  CHECK(pfc::choose_outcome({outcome(5, true), outcome(4)}, 1.25) == 0);  // fewer pairs: no
  CHECK(pfc::choose_outcome({outcome(4, true), outcome(4, true)}, 1.25) == 0);
  // A verified set is never replaced by an unverified one of similar size.
  CHECK(pfc::choose_outcome({outcome(4), outcome(5, true)}, 1.25) == 0);
  // ... but by clearly more pairs, verified or not (as before the flag).
  CHECK(pfc::choose_outcome({outcome(4), outcome(6, true)}, 1.25) == 1);
}

TEST_CASE("selection: kernels to try are Σ2 and the distinct proposals", "[selection]") {
  const auto s2 = kernel({{0, 0}, {1, 1}, {2, 2}});
  const auto same = kernel({{2, 2}, {0, 0}, {1, 1}});  // Σ2 in another order
  const auto other = kernel({{0, 1}, {1, 0}});
  const std::vector<std::vector<pfc::MatchPair>> proposals{same, other, {}, other};
  const auto all = pfc::kernels_to_try(s2, proposals, true);
  REQUIRE(all.size() == 2);
  CHECK(all[0].size() == 3);
  CHECK(all[1].size() == 2);
  CHECK(all[1][0].pair.a == 0);
  CHECK(all[1][0].pair.b == 1);
  CHECK(pfc::kernels_to_try(s2, proposals, false).size() == 1);
}

TEST_CASE("selection: scale mode names", "[selection]") {
  for (auto mode : {pfc::ScaleMode::Own, pfc::ScaleMode::Common, pfc::ScaleMode::Auto})
    CHECK(pfc::parse_scale_mode(pfc::to_string(mode)) == mode);
  CHECK_THROWS_AS(pfc::parse_scale_mode("mine"), pfc::Error);
}

namespace {

// n feature points on a line, 10 mesh units apart (s = 100, so the
// verification's exclusion 0.05 s = 5 units: only a point itself is near).
pfc::FeatureSide line_side(int n) {
  pfc::FeatureSide s;
  s.scale = 100;
  s.geodesics.resize(n, n);
  for (int i = 0; i < n; ++i) {
    s.features.push_back({i, pfc::FeatureType::Max, 0.0, 1.0});
    for (int j = 0; j < n; ++j) s.geodesics(i, j) = 10.0 * std::abs(i - j);
  }
  return s;
}

pfc::KernelOutcome outcome_of(std::initializer_list<std::pair<int, int>> ab, bool unverified = false) {
  pfc::KernelOutcome o;
  o.pairs = kernel(ab);
  o.unverified = unverified;
  return o;
}

}  // namespace

TEST_CASE("selection: among contradicting results of comparable size, the one the others confirm is kept",
          "[selection]") {
  const pfc::FeatureSide a = line_side(10), b = line_side(10);
  const double e = 5;
  // The first and largest result: right on 0..5, and a group 6..9 sent
  // reversed onto itself (consistent among itself, as a hind paw matched to
  // the other one is); two results of 9 pairs, right, contradict it there.
  const pfc::KernelOutcome swapped =
      outcome_of({{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}, {5, 5}, {6, 9}, {7, 8}, {8, 7}, {9, 6}});
  const pfc::KernelOutcome right1 = outcome_of({{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}, {5, 5}, {6, 6}, {7, 7}, {8, 8}});
  const pfc::KernelOutcome right2 = outcome_of({{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}, {5, 5}, {7, 7}, {8, 8}, {9, 9}});
  const std::vector<pfc::KernelOutcome> outcomes{swapped, right1, right2};
  // The size rule keeps the first (9 is not more than 1.25 x 10) ...
  REQUIRE(pfc::choose_outcome(outcomes, 1.25) == 0);
  // ... the agreement rule the one both others confirm most (ties: the earlier).
  CHECK(pfc::choose_by_agreement(outcomes, 0, 1.25, a, b, e, e) == 1);

  // Not contradicted (a subset that agrees): the size rule's choice stays.
  const std::vector<pfc::KernelOutcome> agreeing{right1, outcome_of({{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}, {5, 5}, {6, 6}, {7, 7}})};
  CHECK(pfc::choose_by_agreement(agreeing, 0, 1.25, a, b, e, e) == 0);
  // Results too small to compare (below 1/margin of the chosen size) or
  // unverified ones do not overrule a verified choice.
  const std::vector<pfc::KernelOutcome> small{swapped, outcome_of({{0, 0}, {1, 1}, {6, 6}, {7, 7}}),
                                              outcome_of({{0, 0}, {1, 1}, {2, 2}, {8, 8}, {9, 9}})};
  CHECK(pfc::choose_by_agreement(small, 0, 1.25, a, b, e, e) == 0);
  const std::vector<pfc::KernelOutcome> unverified{swapped, outcome_of({{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}, {5, 5}, {6, 6}, {7, 7}, {8, 8}}, true),
                                                   outcome_of({{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}, {5, 5}, {7, 7}, {8, 8}, {9, 9}}, true)};
  CHECK(pfc::choose_by_agreement(unverified, 0, 1.25, a, b, e, e) == 0);
  CHECK(pfc::choose_by_agreement(outcomes, -1, 1.25, a, b, e, e) == -1);
}

namespace {

// Ten anchors on a line, 100 mesh units apart, and beside each a feature 2
// units away on S but 1.3 units on S~ (a feature point of another meshing
// placed a little differently); s = 1000, so the kernel's separation 0.03 s
// is 30 units.
pfc::FeatureSide clustered_side(double offset) {
  pfc::FeatureSide s;
  s.scale = 1000;
  std::vector<double> at;
  for (int i = 0; i < 10; ++i) at.push_back(100.0 * i);
  for (int i = 0; i < 10; ++i) at.push_back(100.0 * i + offset);
  const int n = static_cast<int>(at.size());
  s.geodesics.resize(n, n);
  for (int i = 0; i < n; ++i) {
    s.features.push_back({i, pfc::FeatureType::Max, 0.0, 1.0});
    for (int j = 0; j < n; ++j) s.geodesics(i, j) = std::abs(at[i] - at[j]);
  }
  return s;
}

}  // namespace

TEST_CASE("selection: the extension adds the points of clusters that the plain tau test refuses", "[selection]") {
  pfc::Matches m;
  m.a = clustered_side(2.0);
  m.b = clustered_side(1.3);
  for (int i = 0; i < 10; ++i) {
    pfc::MatchPair p;
    p.pair = {i, i};
    m.pairs.push_back(p);
  }
  pfc::CompletionParams completion;  // tau 0.75: 2 against 1.3 units is 0.65
  pfc::OrientationParams orientation;
  orientation.enabled = false;
  pfc::ObserverParams observers;
  observers.enabled = false;
  const pfc::VerificationParams verification;
  pfc::SelectionParams selection;
  selection.extend = false;
  const pfc::SelectionResult plain = pfc::complete_and_select(m, completion, orientation, observers, verification, selection);
  CHECK(plain.best.pairs.size() == 10);  // the completion refuses every cluster point
  CHECK(plain.best.n_extended == 0);

  selection.extend = true;  // slack 0.03 s: (2 + 30) / (1.3 + 30) = 0.98
  const pfc::SelectionResult extended =
      pfc::complete_and_select(m, completion, orientation, observers, verification, selection);
  REQUIRE(extended.best.pairs.size() == 20);
  CHECK(extended.best.n_extended == 10);
  for (const pfc::MatchPair& p : extended.best.pairs) CHECK(p.pair.a == p.pair.b);  // each to its own partner
  CHECK(extended.chosen == plain.chosen);

  selection.extend_slack = 0;  // no slack: nothing to add, the chosen result stays
  CHECK(pfc::complete_and_select(m, completion, orientation, observers, verification, selection).best.pairs.size() == 10);
}
