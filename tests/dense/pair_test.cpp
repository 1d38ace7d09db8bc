// Tests of common/dense/pair.h: the mutual-nearest rule on
// constructed points (mutual pairs kept; a one-sided choice, another type, a
// partner beyond the radius, a nearest feature already paired or without an
// image refused), and Σ3 extended through a known map on the creature pair
// (synthetic/shape.h, pose 0 against pose 1, true map the identity): every
// unmatched feature with its true partner nearby is added, origin dense, the
// matched ones untouched, decoys never chosen; another mesh's map refused.
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "dense/pair.h"
#include "synthetic/shape.h"
#include "test_support.h"

namespace {

pfc::PairingPoint point(double x, pfc::FeatureType type, double image_x, bool open = true, bool has_image = true) {
  pfc::PairingPoint p;
  p.at = pfc::Mesh::Point(x, 0, 0);
  p.type = type;
  p.image = pfc::Mesh::Point(image_x, 0, 0);
  p.has_image = has_image;
  p.open = open;
  return p;
}

// The identity map of `src` onto `dst` (same connectivity): each vertex at
// the corner of a face that holds it.
std::vector<pfc::SurfacePoint> identity_map(const pfc::Mesh& src) {
  const std::vector<pfc::Triangle> t = pfc::mesh_triangles(src);
  std::vector<pfc::SurfacePoint> out(src.n_vertices());
  for (size_t f = 0; f < t.size(); ++f)
    for (int c = 0; c < 3; ++c) {
      pfc::SurfacePoint& p = out[static_cast<size_t>(t[f][static_cast<size_t>(c)])];
      if (p.face >= 0) continue;
      p.vertex = t[f][static_cast<size_t>(c)];
      p.face = static_cast<int>(f);
      p.bary = {0, 0, 0};
      p.bary[static_cast<size_t>(c)] = 1;
    }
  return out;
}

}  // namespace

TEST_CASE("feature pairs: mutual nearest features of one type within the radius", "[dense][pair]") {
  using pfc::FeatureType;
  const FeatureType mx = FeatureType::Max, mn = FeatureType::Min;
  // a0 -> b0 and back: a pair. a1's image is nearest to b1, but b1's image
  // is nearest to a2: no pair for a1, and a2 pairs with b1 only if b1's
  // nearest a2 also chooses b1 (it does). a3 is a minimum: the maximum b2 at
  // its image is not of its type. a4's partner b3 lies beyond the radius.
  std::vector<pfc::PairingPoint> a{point(0, mx, 0.01),    point(1, mx, 1.02), point(1.05, mx, 1.01),
                                   point(2, mn, 2.0),     point(3, mx, 3.3)};
  std::vector<pfc::PairingPoint> b{point(0, mx, 0.0),     point(1.01, mx, 1.049), point(2, mx, 2.0),
                                   point(3.5, mx, 3.0)};
  auto pairs = pfc::mutual_nearest_features(a, b, 0.1, 0.1);
  REQUIRE(pairs.size() == 2);
  CHECK(pairs[0] == std::pair<int, int>(0, 0));
  CHECK(pairs[1] == std::pair<int, int>(2, 1));
  // A wider radius admits a4 and b3.
  pairs = pfc::mutual_nearest_features(a, b, 1, 1);
  CHECK(std::find(pairs.begin(), pairs.end(), std::pair<int, int>(4, 3)) != pairs.end());
  // b0 already paired: a0's nearest is closed, so a0 stays unmatched (it
  // does not fall back to a farther feature).
  b[0].open = false;
  b.push_back(point(0.05, mx, 0.0));
  pairs = pfc::mutual_nearest_features(a, b, 0.1, 0.1);
  for (const auto& p : pairs) CHECK(p.first != 0);
  // Without an image nothing pairs.
  b[0].open = true;
  a[0].has_image = false;
  pairs = pfc::mutual_nearest_features(a, b, 0.1, 0.1);
  for (const auto& p : pairs) CHECK(p.first != 0);
}

TEST_CASE("feature pairs: Σ3 extended through the map of the creature pair", "[dense][pair]") {
  const pfc::Mesh a = pfc::make_creature(0, 3), b = pfc::make_creature(1, 3);
  REQUIRE(a.n_vertices() == b.n_vertices());
  pfc::DenseMap map;
  map.a = pfc::mesh_info(a);
  map.b = pfc::mesh_info(b);
  map.orientation = "direct";
  map.a_to_b = identity_map(b);  // b's faces hold the identity's images (same connectivity)
  map.b_to_a = identity_map(a);
  const int n = static_cast<int>(a.n_vertices());
  // 40 spread vertices are features on both meshes; the first 8 are paired in
  // Σ3. Of the rest, every even one is a maximum on both sides and pairs;
  // every odd one is a maximum on a and a minimum on b: no partner of its type.
  pfc::Matches m;
  m.stage = "sigma3";
  m.a.mesh = map.a;
  m.b.mesh = map.b;
  std::vector<int> vertices;
  for (int i = 0; i < 40; ++i) vertices.push_back(static_cast<int>((static_cast<long>(i) * 7919) % n));
  for (size_t i = 0; i < vertices.size(); ++i) {
    const bool decoy = i >= 8 && i % 2 == 1;
    m.a.features.push_back({vertices[i], pfc::FeatureType::Max, 0, 0});
    m.b.features.push_back({vertices[i], decoy ? pfc::FeatureType::Min : pfc::FeatureType::Max, 0, 0});
    if (i < 8) m.pairs.push_back({{static_cast<int>(i), static_cast<int>(i)}, 0, pfc::PairOrigin::Completion, -1});
  }
  m.summary = pfc::json{{"n_pairs", 8}, {"orientation", {{"kept", "direct"}}}};
  pfc::PairParams params;
  const pfc::PairResult out = pfc::run_pair(m, map, a, b, params);
  CHECK(out.n_added == 16);
  REQUIRE(out.matches.pairs.size() == 24);
  for (size_t i = 0; i < 8; ++i) CHECK(out.matches.pairs[i].origin == pfc::PairOrigin::Completion);
  for (size_t i = 8; i < out.matches.pairs.size(); ++i) {
    const pfc::MatchPair& p = out.matches.pairs[i];
    CHECK(p.origin == pfc::PairOrigin::Dense);
    CHECK(p.pair.a == p.pair.b);  // the true partner
    CHECK(p.pair.a % 2 == 0);     // never a decoy
    CHECK(p.cost < 1e-9);         // the features sit exactly at each other's image
  }
  CHECK(out.matches.summary["n_pairs"] == 24);
  CHECK(out.matches.summary["orientation"]["kept"] == "direct");  // pfc-complete's record is kept
  CHECK(out.matches.summary["map_pairs"]["n_added"] == 16);
  CHECK(out.matches.history["pair"]["radius"] == params.radius);
  // A map of another mesh is refused.
  const pfc::Mesh c = pfc::make_creature(2, 3);
  pfc::DenseMap other = map;
  other.b = pfc::mesh_info(c);
  CHECK_THROWS_WITH(pfc::run_pair(m, other, a, b, params, "m.json"),
                    Catch::Contains("'m.json' was made for another mesh"));
  CHECK_THROWS_WITH(pfc::run_pair(m, map, a, c, params), Catch::Contains("mesh b"));
  params.radius = 0;
  CHECK_THROWS_AS(pfc::run_pair(m, map, a, b, params), pfc::Error);
}
