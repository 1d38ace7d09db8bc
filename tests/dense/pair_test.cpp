// Tests of common/dense/pair.h: the mutual-nearest rule on
// constructed points (mutual pairs kept; a one-sided choice, another type, a
// partner beyond the radius, a nearest feature already paired or without an
// image refused), and Σ3 extended through a known map on the creature pair
// (synthetic/shape.h, pose 0 against pose 1, true map the identity): every
// unmatched feature with its true partner nearby is added, origin dense, the
// matched ones untouched, decoys never chosen; another mesh's map refused.
// How a map turns (direct_share, local_direct_share) on flat grids: the
// identity, a map that mirrors a disc, a mirrored map, and a fine grid sent
// to a coarse one with an error larger than its faces; pairs read off the
// mirrored disc left out. The Σ3 pairs pfc-dense made its map without
// (method.contradicted_pairs) left out, their features open again; records that do
// not name pairs of the matches refused.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "dense/pair.h"
#include "io/info.h"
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

// The surface point of the flat grid make_grid(size, n) at (x, y) (clamped
// to the square): its face and barycentrics, its vertex the nearest corner.
pfc::SurfacePoint grid_point(double size, int n, double x, double y) {
  const double h = size / (n - 1);
  const double u = std::clamp(x / h, 0.0, n - 1.0), v = std::clamp(y / h, 0.0, n - 1.0);
  const int i = std::min(static_cast<int>(u), n - 2), j = std::min(static_cast<int>(v), n - 2);
  const double fu = u - i, fv = v - j;
  const int a = i * n + j, b = (i + 1) * n + j, c = (i + 1) * n + j + 1, d = i * n + j + 1;
  pfc::SurfacePoint p;
  p.face = 2 * (i * (n - 1) + j);
  if (fu >= fv) {
    p.bary = {1 - fu, fu - fv, fv};  // triangle (a, b, c)
    p.vertex = fu < 0.5 ? a : (fv < 0.5 ? b : c);
  } else {
    p.face += 1;
    p.bary = {1 - fv, fu, fv - fu};  // triangle (a, c, d)
    p.vertex = fv < 0.5 ? a : (fu < 0.5 ? d : c);
  }
  return p;
}

// The map of grid `src` onto grid (size, n) sending each vertex p to f(p).
template <class F>
std::vector<pfc::SurfacePoint> grid_map(const pfc::Mesh& src, double size, int n, F f) {
  std::vector<pfc::SurfacePoint> out;
  for (const pfc::Mesh::Point& p : pfc::mesh_points(src)) {
    const pfc::Mesh::Point q = f(p);
    out.push_back(grid_point(size, n, q[0], q[1]));
  }
  return out;
}

}  // namespace

TEST_CASE("map orientation: direct, mirrored, a mirrored disc, a fine source", "[dense][pair]") {
  const double size = 1;
  const int n = 41;
  const pfc::Mesh g = pfc::make_grid(size, n);
  const std::vector<pfc::Mesh::Point> pts = pfc::mesh_points(g);
  const std::vector<pfc::Triangle> tris = pfc::mesh_triangles(g);
  const int centre = 20 * n + 20, corner = 3 * n + 3;  // (0.5, 0.5) and (0.075, 0.075)
  const auto identity = grid_map(g, size, n, [](const pfc::Mesh::Point& p) { return p; });
  CHECK(pfc::direct_share(pts, tris, identity, pts, tris) == Approx(1));
  auto shares = pfc::local_direct_share(pts, tris, identity, pts, tris, {centre, corner}, 0.1);
  CHECK(shares[0] == Approx(1));
  CHECK(shares[1] == Approx(1));
  // Mirrored as a whole (x -> 1 - x).
  const auto mirror = grid_map(g, size, n, [](const pfc::Mesh::Point& p) { return pfc::Mesh::Point(1 - p[0], p[1], 0); });
  CHECK(pfc::direct_share(pts, tris, mirror, pts, tris) == Approx(0));
  // Direct, but the disc of radius 0.25 about the centre mirrored in itself
  // (x -> 1 - x there): near 0 inside, 1 far from it.
  auto disc = [](const pfc::Mesh::Point& p) {
    const double dx = p[0] - 0.5, dy = p[1] - 0.5;
    return dx * dx + dy * dy < 0.25 * 0.25 ? pfc::Mesh::Point(1 - p[0], p[1], 0) : p;
  };
  const auto folded = grid_map(g, size, n, disc);
  const double whole = pfc::direct_share(pts, tris, folded, pts, tris);
  CHECK(whole > 0.7);
  CHECK(whole < 0.9);  // the disc is a fifth of the square
  shares = pfc::local_direct_share(pts, tris, folded, pts, tris, {centre, corner}, 0.1);
  CHECK(shares[0] == Approx(0));
  CHECK(shares[1] == Approx(1));
  CHECK_THROWS_AS(pfc::local_direct_share(pts, tris, folded, pts, tris, {n * n}, 0.1), pfc::Error);
  // A fine grid (161²) onto the coarse one, each image off by up to 2 fine
  // edges at random: the fine faces' images turn either way (42 % of them
  // over), but their signed areas mostly cancel, and the share of image area
  // stays nearer the map's own (1) than the share of faces.
  const int nf = 161;
  const pfc::Mesh fine = pfc::make_grid(size, nf);
  const std::vector<pfc::Mesh::Point> fpts = pfc::mesh_points(fine);
  const std::vector<pfc::Triangle> ftris = pfc::mesh_triangles(fine);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-2 * size / (nf - 1), 2 * size / (nf - 1));
  const auto noisy = grid_map(fine, size, n, [&](const pfc::Mesh::Point& p) {
    return pfc::Mesh::Point(p[0] + jitter(rng), p[1] + jitter(rng), 0);
  });
  int over = 0;
  for (const pfc::Triangle& t : ftris) {
    pfc::Mesh::Point q[3];
    for (size_t k = 0; k < 3; ++k) {
      const pfc::SurfacePoint& sp = noisy[static_cast<size_t>(t[k])];
      q[k] = pfc::surface_position(pts, tris, sp);
    }
    if (OpenMesh::cross(q[1] - q[0], q[2] - q[0])[2] < 0) ++over;
  }
  CHECK(over > static_cast<int>(ftris.size()) / 4);
  const double by_area = pfc::direct_share(fpts, ftris, noisy, pts, tris);
  const double by_count = 1 - static_cast<double>(over) / static_cast<double>(ftris.size());
  CAPTURE(by_area, by_count);
  CHECK(by_count < 0.6);  // 0.58
  CHECK(by_area > 0.63);  // 0.66
}

TEST_CASE("feature pairs: pairs read off a mirrored region left out", "[dense][pair]") {
  const double size = 1;
  const int n = 41;
  const pfc::Mesh g = pfc::make_grid(size, n);
  auto disc = [](const pfc::Mesh::Point& p) {
    const double dx = p[0] - 0.5, dy = p[1] - 0.5;
    return dx * dx + dy * dy < 0.25 * 0.25 ? pfc::Mesh::Point(1 - p[0], p[1], 0) : p;
  };
  pfc::DenseMap map;
  map.a = map.b = pfc::mesh_info(g);
  map.orientation = "direct";
  map.a_to_b = map.b_to_a = grid_map(g, size, n, disc);  // the disc's reflection is its own inverse
  // Features on a at (0.45, 0.5) and (0.1, 0.1) and one Σ3 pair at (0.9, 0.9);
  // on b at the images: (0.55, 0.5), (0.1, 0.1), (0.9, 0.9).
  auto id = [n](int i, int j) { return i * n + j; };
  pfc::Matches m;
  m.stage = "sigma3";
  m.a.mesh = m.b.mesh = map.a;
  m.a.features = {{id(36, 36), pfc::FeatureType::Max, 0, 0}, {id(18, 20), pfc::FeatureType::Max, 0, 0},
                  {id(4, 4), pfc::FeatureType::Max, 0, 0}};
  m.b.features = {{id(36, 36), pfc::FeatureType::Max, 0, 0}, {id(22, 20), pfc::FeatureType::Max, 0, 0},
                  {id(4, 4), pfc::FeatureType::Max, 0, 0}};
  m.pairs.push_back({{0, 0}, 0, pfc::PairOrigin::Completion, -1});
  pfc::PairParams params;
  params.radius = 0.01;
  pfc::PairResult out = pfc::run_pair(m, map, g, g, params);
  CHECK(out.n_added == 1);  // (0.1, 0.1) only
  REQUIRE(out.matches.pairs.size() == 2);
  CHECK(out.matches.pairs[1].pair.a == 2);
  CHECK(out.n_reversed == 1);
  CHECK(out.n_sigma3_reversed == 0);
  CHECK(out.matches.summary["map_pairs"]["sigma3_reversed"].empty());
  CHECK(out.matches.warnings.empty());
  const pfc::json& rec = out.matches.summary["map_pairs"];
  CHECK(rec["n_reversed"] == 1);
  REQUIRE(rec["reversed"].size() == 1);
  CHECK(rec["reversed"][0]["a"] == 1);
  CHECK(rec["reversed"][0]["direct_share_a"].get<double>() < 0.1);
  CHECK(out.matches.history["pair"]["orientation_radius"] == params.orientation_radius);
  // Without the check both are added; a mirrored map takes the disc's pair
  // and leaves out the direct one.
  params.orientation_radius = 0;
  CHECK(pfc::run_pair(m, map, g, g, params).n_added == 2);
  params.orientation_radius = 0.1;
  map.orientation = "mirrored";
  out = pfc::run_pair(m, map, g, g, params);
  // The disc's pair turns as the map does, but the map turns over at all of
  // Σ3: it disagrees with Σ3 as a whole, so nothing is read off it.
  CHECK(out.n_added == 0);
  CHECK(out.n_withheld == 1);
  REQUIRE(out.matches.pairs.size() == 1);
  {
    const pfc::json& withheld_rec = out.matches.summary["map_pairs"];
    CHECK(withheld_rec["n_withheld"] == 1);
    REQUIRE(withheld_rec["withheld"].size() == 1);
    CHECK(withheld_rec["withheld"][0]["a"] == 1);
    CHECK(withheld_rec["withheld_because"] == pfc::json::array({"map_turns_over"}));
    pfc_test::TempDir dir;  // pfc-info says so
    const std::string path = dir.path + "/c.json";
    pfc::write_matches(path, out.matches, pfc::Producer{"test", {}, pfc::json::object()});
    CHECK_THAT(pfc::describe_file(path),
               Catch::Contains("1 withheld (the map disagrees with Σ3 as a whole: map_turns_over)"));
  }
  CHECK(out.n_sigma3_reversed == 1);  // the Σ3 pair at (0.9, 0.9) turns directly
  {
    const pfc::json& listed = out.matches.summary["map_pairs"]["sigma3_reversed"];
    REQUIRE(listed.size() == 1);
    CHECK(listed[0]["a"] == 0);
    CHECK(listed[0]["b"] == 0);
    CHECK(listed[0]["direct_share_a"].get<double>() > 0.9);
  }
  // That is all of Σ3: the result is flagged.
  REQUIRE(out.matches.warnings.size() == 1);
  CHECK(out.matches.warnings[0]["code"] == "map_turns_over");
  CHECK(out.matches.warnings[0]["severity"] == "untrusted");
  CHECK(out.matches.warnings[0]["n_sigma3_reversed"] == 1);
  // The map's own warnings (pfc-dense's) join the result's, once.
  params.orientation_radius = 0;
  map.warnings = pfc::json::array({{{"code", "map_orientation_differs"}, {"severity", "untrusted"}, {"message", "x"}},
                                   7, {{"code", "no message"}}});  // the last two not warnings: left out
  m.warnings = pfc::json::array();
  out = pfc::run_pair(m, map, g, g, params);
  REQUIRE(out.matches.warnings.size() == 1);
  CHECK(out.matches.warnings[0]["code"] == "map_orientation_differs");
  // The map turns other than Σ3 was kept: both pairs it makes are withheld.
  CHECK(out.n_added == 0);
  CHECK(out.n_withheld == 2);
  CHECK(out.matches.summary["map_pairs"]["withheld_because"] == pfc::json::array({"map_orientation_differs"}));
  // Another stage's warning changes nothing (pfc-dense itself leaves
  // map_orientation_differs out when the map was made without most of Σ3).
  {
    pfc::DenseMap other = map;
    other.warnings.push_back({{"code", "large_component_ignored"}, {"severity", "untrusted"}, {"message", "x"}});
    const pfc::PairResult r = pfc::run_pair(m, other, g, g, params);
    CHECK(r.n_added == 0);
    CHECK(r.n_withheld == 2);
    other.warnings = pfc::json::array({other.warnings.back()});  // that warning alone
    CHECK(pfc::run_pair(m, other, g, g, params).n_added == 2);
  }
  {
    pfc::DenseMap other = map;
    other.warnings = pfc::json::array({{{"code", "map_orientation_differs"}, {"severity", "note"}, {"message", "x"}}});
    CHECK(pfc::run_pair(m, other, g, g, params).n_added == 2);
  }
  m.warnings = pfc::json::array({map.warnings[0]});  // already in Σ3 (copied): not twice
  CHECK(pfc::run_pair(m, map, g, g, params).matches.warnings.size() == 1);
  params.orientation_radius = -1;
  CHECK_THROWS_AS(pfc::run_pair(m, map, g, g, params), pfc::Error);
}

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

TEST_CASE("feature pairs: the Σ3 pairs the map was made without are left out, their features open", "[dense][pair]") {
  const pfc::Mesh a = pfc::make_creature(0, 3), b = pfc::make_creature(1, 3);
  pfc::DenseMap map;
  map.a = pfc::mesh_info(a);
  map.b = pfc::mesh_info(b);
  map.orientation = "direct";
  map.a_to_b = identity_map(b);
  map.b_to_a = identity_map(a);
  // 12 features on both meshes at the same vertices; Σ3 pairs the first 8,
  // pair 2 wrongly (feature 2 of a with feature 9 of b).
  pfc::Matches m;
  m.stage = "sigma3";
  m.a.mesh = map.a;
  m.b.mesh = map.b;
  const int n = static_cast<int>(a.n_vertices());
  for (int i = 0; i < 12; ++i) {
    const int v = static_cast<int>((static_cast<long>(i) * 7919) % n);
    m.a.features.push_back({v, pfc::FeatureType::Max, 0, 0});
    m.b.features.push_back({v, pfc::FeatureType::Max, 0, 0});
  }
  for (int i = 0; i < 8; ++i) m.pairs.push_back({{i, i == 2 ? 9 : i}, 0, pfc::PairOrigin::Completion, -1});
  auto record = [](bool dropped, pfc::json turned) {
    return pfc::json{{"radius", 0.1}, {"dropped", dropped}, {"pairs", std::move(turned)}};
  };
  pfc::PairParams params;
  map.method = pfc::json{{"contradicted_pairs", record(true, pfc::json::array({{{"pair", 2}, {"a", 2}, {"b", 9},
                                                                          {"direct_share_a", 0.0},
                                                                          {"direct_share_b", 0.0}}}))}};
  const pfc::PairResult out = pfc::run_pair(m, map, a, b, params, "m.json");
  CHECK(out.n_dropped == 1);
  const pfc::json& rec = out.matches.summary["map_pairs"];
  CHECK(rec["n_dropped"] == 1);
  REQUIRE(rec["dropped"].size() == 1);
  CHECK(rec["dropped"][0]["pair"] == 2);
  CHECK(rec["n_sigma3"] == 8);
  // Σ3 less pair 2, then what the map pairs of the open features: 2-2 (the
  // dropped pair's a and b's feature 2 are open again), 8-8, 10-10, 11-11;
  // b's feature 9 pairs with a's 9.
  std::vector<std::pair<int, int>> got;
  for (const pfc::MatchPair& p : out.matches.pairs) got.emplace_back(p.pair.a, p.pair.b);
  for (int i : {0, 1, 3, 4, 5, 6, 7}) CHECK(std::count(got.begin(), got.end(), std::pair<int, int>(i, i)) == 1);
  CHECK(std::count(got.begin(), got.end(), std::pair<int, int>(2, 9)) == 0);
  for (int i : {2, 8, 9, 10, 11}) CHECK(std::count(got.begin(), got.end(), std::pair<int, int>(i, i)) == 1);
  CHECK(out.matches.pairs.size() == 12);
  CHECK(out.matches.summary["n_pairs"] == 12);
  {  // pfc-info says so.
    pfc_test::TempDir dir;
    const std::string path = dir.path + "/c.json";
    pfc::write_matches(path, out.matches, pfc::Producer{"test", {}, pfc::json::object()});
    CHECK_THAT(pfc::describe_file(path), Catch::Contains("1 of Σ3's left out (the map contradicted them"));
  }
  // "dropped": false (the map was made with them): nothing left out.
  map.method["contradicted_pairs"]["dropped"] = false;
  const pfc::PairResult kept = pfc::run_pair(m, map, a, b, params, "m.json");
  CHECK(kept.n_dropped == 0);
  // The map does not confirm the wrong pair 2-9: it is replaced by the map's
  // 2-2 (the first of the two equally near), and b's 9 then pairs with a's 9.
  CHECK(kept.n_replaced == 1);
  CHECK(kept.matches.pairs.size() == 8 + 4);  // 8-8, 9-9, 10-10, 11-11 added
  CHECK(kept.matches.pairs[2].pair.a == 2);
  CHECK(kept.matches.pairs[2].pair.b == 2);
  {
    pfc::PairParams no_replace = params;
    no_replace.replace = false;
    const pfc::PairResult r = pfc::run_pair(m, map, a, b, no_replace, "m.json");
    CHECK(r.matches.pairs.size() == 8 + 3);  // 8-8, 10-10, 11-11 (a's 9 and b's 2 nearest to each other's taken)
    CHECK(r.matches.pairs[2].pair.b == 9);
  }
  // No record (another tool's map): nothing left out.
  map.method = pfc::json::object();
  CHECK(pfc::run_pair(m, map, a, b, params, "m.json").n_dropped == 0);
  // A record that does not name pairs of these matches is refused.
  for (const pfc::json& bad : {pfc::json{{"pair", 8}, {"a", 8}, {"b", 8}}, pfc::json{{"pair", 2}, {"a", 2}, {"b", 2}},
                               pfc::json{{"pair", -1}, {"a", 2}, {"b", 9}}, pfc::json{{"pair", 2}}}) {
    INFO(bad.dump());
    map.method = pfc::json{{"contradicted_pairs", record(true, pfc::json::array({bad}))}};
    CHECK_THROWS_WITH(pfc::run_pair(m, map, a, b, params, "m.json"),
                      Catch::Contains("m.json: method.contradicted_pairs does not name pairs of these matches"));
  }
  map.method = pfc::json{{"contradicted_pairs", {{"pairs", pfc::json::array()}}}};
  CHECK_THROWS_AS(pfc::run_pair(m, map, a, b, params, "m.json"), pfc::Error);
  // The same pair twice.
  const pfc::json twice{{"pair", 2}, {"a", 2}, {"b", 9}};
  map.method = pfc::json{{"contradicted_pairs", record(true, pfc::json::array({twice, twice}))}};
  CHECK_THROWS_AS(pfc::run_pair(m, map, a, b, params, "m.json"), pfc::Error);
}

TEST_CASE("feature pairs: a Σ3 pair the map does not confirm is replaced by the map's pair", "[dense][pair]") {
  // The identity map of a flat grid (spacing 0.025). A: x0 (0.3, 0.3), x1
  // (0.7, 0.7), x2 (0.2, 0.75); B: y0 (0.35, 0.3), y1 (0.3, 0.3), y2 (0.7, 0.7),
  // y3 (0.2, 0.75). Σ3: (x0, y0), two grid steps off, and (x2, y3), exact.
  const double size = 1;
  const int n = 41;
  const pfc::Mesh g = pfc::make_grid(size, n);
  pfc::DenseMap map;
  map.a = map.b = pfc::mesh_info(g);
  map.orientation = "direct";
  map.a_to_b = map.b_to_a = identity_map(g);
  auto id = [n](int i, int j) { return i * n + j; };
  const pfc::FeatureType t = pfc::FeatureType::Max;
  pfc::Matches m;
  m.stage = "sigma3";
  m.a.mesh = m.b.mesh = map.a;
  m.a.features = {{id(12, 12), t, 0, 0}, {id(28, 28), t, 0, 0}, {id(8, 30), t, 0, 0}};
  m.b.features = {{id(14, 12), t, 0, 0}, {id(12, 12), t, 0, 0}, {id(28, 28), t, 0, 0}, {id(8, 30), t, 0, 0}};
  m.pairs.push_back({{0, 0}, 0, pfc::PairOrigin::Completion, -1});
  m.pairs.push_back({{2, 3}, 0, pfc::PairOrigin::Alternative, -1});
  pfc::PairParams params;
  params.radius = 0.01;
  const pfc::PairResult out = pfc::run_pair(m, map, g, g, params);
  // (x0, y0) becomes (x0, y1) in its place, origin dense; (x2, y3) stays;
  // (x1, y2) is added; y0 is open again, with no partner.
  CHECK(out.n_replaced == 1);
  CHECK(out.n_added == 1);
  REQUIRE(out.matches.pairs.size() == 3);
  CHECK(out.matches.pairs[0].pair.a == 0);
  CHECK(out.matches.pairs[0].pair.b == 1);
  CHECK(out.matches.pairs[0].origin == pfc::PairOrigin::Dense);
  CHECK(out.matches.pairs[0].cost < 1e-9);
  CHECK(out.matches.pairs[1].pair.a == 2);
  CHECK(out.matches.pairs[1].pair.b == 3);
  CHECK(out.matches.pairs[1].origin == pfc::PairOrigin::Alternative);
  CHECK(out.matches.pairs[2].pair.a == 1);
  CHECK(out.matches.pairs[2].pair.b == 2);
  const pfc::json& rec = out.matches.summary["map_pairs"];
  CHECK(rec["n_replaced"] == 1);
  REQUIRE(rec["replaced"].size() == 1);
  CHECK(rec["replaced"][0] == pfc::json({{"a", 0}, {"b", 0}, {"by", {{"a", 0}, {"b", 1}}}}));
  CHECK(out.matches.history["pair"]["replace"] == true);
  CHECK(out.matches.summary["n_pairs"] == 3);
  {
    pfc_test::TempDir dir;  // pfc-info says so
    const std::string path = dir.path + "/c.json";
    pfc::write_matches(path, out.matches, pfc::Producer{"test", {}, pfc::json::object()});
    CHECK_THAT(pfc::describe_file(path), Catch::Contains("1 of Σ3's replaced"));
  }
  // One direction confirming is enough: with y0 one step off (0.325, 0.3)
  // and the radius 0.03, x0 is y0's nearest feature through the map (y0 is
  // not x0's: y1 is), so the pair stands.
  {
    pfc::Matches near = m;
    near.b.features[0].vertex = id(13, 12);
    pfc::PairParams wide = params;
    wide.radius = 0.03;
    const pfc::PairResult r = pfc::run_pair(near, map, g, g, wide);
    CHECK(r.n_replaced == 0);
    CHECK(r.matches.pairs[0].pair.b == 0);
  }
  // Without --replace, or when the map's partner is not open (y1 in another
  // Σ3 pair), the pair stays.
  {
    pfc::PairParams off = params;
    off.replace = false;
    const pfc::PairResult r = pfc::run_pair(m, map, g, g, off);
    CHECK(r.n_replaced == 0);
    CHECK(r.matches.pairs[0].pair.b == 0);
    CHECK(r.n_added == 1);  // (x1, y2); (x0, y1) is not open: x0 is in Σ3
  }
  {
    pfc::Matches taken = m;
    taken.a.features.push_back({id(36, 4), t, 0, 0});  // x3 (0.9, 0.1), in Σ3 with y1
    taken.pairs.push_back({{3, 1}, 0, pfc::PairOrigin::Completion, -1});
    const pfc::PairResult r = pfc::run_pair(taken, map, g, g, params);
    CHECK(r.n_replaced == 0);
    CHECK(r.matches.pairs[0].pair.b == 0);
    CHECK(r.matches.pairs[2].pair.a == 3);
  }
  // A map that disagrees with Σ3 as a whole replaces nothing: the
  // replacement is withheld with what it would have replaced.
  {
    pfc::DenseMap other = map;
    other.warnings = pfc::json::array({{{"code", "map_orientation_differs"}, {"severity", "untrusted"}, {"message", "x"}}});
    const pfc::PairResult r = pfc::run_pair(m, other, g, g, params);
    CHECK(r.n_replaced == 0);
    CHECK(r.n_added == 0);
    CHECK(r.matches.pairs.size() == 2);
    CHECK(r.matches.pairs[0].pair.b == 0);
    const pfc::json& w = r.matches.summary["map_pairs"]["withheld"];
    CHECK(std::count_if(w.begin(), w.end(), [](const pfc::json& e) {
            return e.contains("replacing") && e["replacing"] == pfc::json({{"a", 0}, {"b", 0}});
          }) == 1);
  }
  // Where the map turns over at the replacement, it is not made.
  {
    pfc::DenseMap mirrored = map;
    auto disc = [](const pfc::Mesh::Point& p) {
      const double dx = p[0] - 0.3, dy = p[1] - 0.3;
      return dx * dx + dy * dy < 0.15 * 0.15 ? pfc::Mesh::Point(0.6 - p[0], p[1], 0) : p;
    };
    mirrored.a_to_b = mirrored.b_to_a = grid_map(g, size, n, disc);
    const pfc::PairResult r = pfc::run_pair(m, mirrored, g, g, params);
    CHECK(r.n_replaced == 0);
    CHECK(r.matches.pairs[0].pair.b == 0);
  }
}
