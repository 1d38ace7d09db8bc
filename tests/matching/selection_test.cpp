// The choice among completed kernels (common/matching/selection.h).
#include <catch2/catch.hpp>

#include "core/error.h"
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
