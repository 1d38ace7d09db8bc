// Tests of common/io/map.h: a pfc.map written and read back whole, the same
// bytes from the same map, and the refusals: another format, wrong lengths,
// ids out of range, barycentrics that are not finite or do not sum to 1, an
// unknown orientation.
#include <string>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "io/map.h"
#include "test_support.h"

namespace {

using pfc::json;
using pfc_test::error_of;
using pfc_test::slurp;
using pfc_test::spit;
using pfc_test::TempDir;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// A map from a 3-vertex mesh a (1 face) to a 4-vertex mesh b (2 faces) and back.
pfc::DenseMap make_map() {
  pfc::DenseMap m;
  m.a = {3, 1, "00000000000000aa"};
  m.b = {4, 2, "00000000000000bb"};
  m.orientation = "mirrored";
  m.a_to_b = {{0, 0, {1, 0, 0}}, {3, 1, {0.25, 0.25, 0.5}}, {2, 1, {0.125, 0.375, 0.5}}};
  m.b_to_a = {{0, 0, {0.5, 0.5, 0}}, {1, 0, {0, 1, 0}}, {2, 0, {0, 0, 1}}, {2, 0, {0.25, 0.25, 0.5}}};
  m.method = json{{"name", "test"}, {"k", 3}};
  return m;
}

pfc::Producer producer() { return {"pfc-dense", {"pfc-dense", "x"}, json{{"k", 3}}}; }

}  // namespace

TEST_CASE("map: pfc.map written and read back whole", "[io][map]") {
  TempDir dir;
  const std::string path = dir.path + "/map.json";
  const pfc::DenseMap m = make_map();
  pfc::write_map(path, m, producer());
  const pfc::DenseMap r = pfc::read_map(path);
  CHECK(r.a.fingerprint == m.a.fingerprint);
  CHECK(r.b.n_vertices == 4);
  CHECK(r.b.n_faces == 2);
  CHECK(r.orientation == "mirrored");
  CHECK(r.method == m.method);
  REQUIRE(r.a_to_b.size() == 3);
  REQUIRE(r.b_to_a.size() == 4);
  for (size_t i = 0; i < 3; ++i) {
    CHECK(r.a_to_b[i].vertex == m.a_to_b[i].vertex);
    CHECK(r.a_to_b[i].face == m.a_to_b[i].face);
    CHECK(r.a_to_b[i].bary == m.a_to_b[i].bary);
  }
  CHECK(r.b_to_a[3].bary[2] == 0.5);
  const json doc = json::parse(slurp(path));
  CHECK(doc["format"] == "pfc.map");
  CHECK(doc["a_to_b"]["vertex"] == json::array({0, 3, 2}));
  // Same map, same bytes.
  const std::string again = dir.path + "/again.json";
  pfc::write_map(again, m, producer());
  CHECK(slurp(again) == slurp(path));
}

TEST_CASE("map: pfc.map refusals", "[io][map]") {
  TempDir dir;
  const std::string path = dir.path + "/map.json";
  pfc::write_map(path, make_map(), producer());
  const json good = json::parse(slurp(path));
  auto refusal = [&](const json& doc) {
    spit(path, doc.dump());
    return error_of([&] { pfc::read_map(path); });
  };
  json d = good;
  d["format"] = "pfc.matches";
  CHECK(contains(refusal(d), "expected pfc.map"));
  d = good;
  d["a_to_b"]["vertex"].erase(0);
  CHECK(contains(refusal(d), "must hold 3 entries"));
  d = good;
  d["a_to_b"]["vertex"][1] = 4;
  CHECK(contains(refusal(d), "a_to_b[1]: vertex 4 out of range"));
  d = good;
  d["b_to_a"]["face"][2] = 1;
  CHECK(contains(refusal(d), "b_to_a[2]: face 1 out of range"));
  d = good;
  d["b_to_a"]["barycentric"][0] = json::array({0.5, 0.5, 0.5});
  CHECK(contains(refusal(d), "sum to"));
  d = good;
  d["b_to_a"]["barycentric"][0] = json::array({0.5, nullptr, 0.5});
  CHECK(contains(refusal(d), "not a number"));
  d = good;
  d["orientation"] = "sideways";
  CHECK(contains(refusal(d), "unknown \"orientation\""));
  d = good;
  d.erase("b_to_a");
  CHECK(contains(refusal(d), "lacks the key \"b_to_a\""));
  // The writer refuses a map that does not cover its meshes.
  pfc::DenseMap m = make_map();
  m.a_to_b.pop_back();
  CHECK(contains(error_of([&] { pfc::write_map(dir.path + "/x.json", m, producer()); }), "one point per vertex"));
  CHECK_FALSE(pfc_test::fs::exists(dir.path + "/x.json"));
}

TEST_CASE("map: vertices without an image (-1, -1, [0, 0, 0]) and warnings round trip", "[io][map]") {
  TempDir dir;
  const std::string path = dir.path + "/map.json";
  pfc::DenseMap m = make_map();
  m.a_to_b[1] = pfc::SurfacePoint{};  // no image
  m.b_to_a[3] = pfc::SurfacePoint{};
  m.warnings = json::array({json{{"code", "components"}, {"mesh", "a"}, {"message", "only its largest"}}});
  pfc::write_map(path, m, producer());
  const json doc = json::parse(slurp(path));
  CHECK(doc["a_to_b"]["vertex"] == json::array({0, -1, 2}));
  CHECK(doc["a_to_b"]["face"][1] == -1);
  CHECK(doc["a_to_b"]["barycentric"][1] == json::array({0, 0, 0}));
  CHECK(doc["warnings"] == m.warnings);
  const pfc::DenseMap r = pfc::read_map(path);
  CHECK_FALSE(pfc::has_image(r.a_to_b[1]));
  CHECK(r.a_to_b[1].face == -1);
  CHECK(r.a_to_b[1].bary == std::array<double, 3>{0, 0, 0});
  CHECK(pfc::has_image(r.a_to_b[2]));
  CHECK_FALSE(pfc::has_image(r.b_to_a[3]));
  CHECK(r.warnings == m.warnings);
  // Without warnings the key is absent (a clean map's bytes are unchanged).
  pfc::write_map(path, make_map(), producer());
  CHECK_FALSE(json::parse(slurp(path)).contains("warnings"));
  CHECK(pfc::read_map(path).warnings.empty());
  // -1 only as the whole triple.
  pfc::write_map(path, m, producer());
  const json good = json::parse(slurp(path));
  auto refusal = [&](const json& d) {
    spit(path, d.dump());
    return error_of([&] { pfc::read_map(path); });
  };
  json d = good;
  d["a_to_b"]["face"][1] = 0;
  CHECK(contains(refusal(d), "a_to_b[1]: a point without an image must be vertex -1, face -1, barycentric [0, 0, 0]"));
  d = good;
  d["a_to_b"]["barycentric"][1] = json::array({1, 0, 0});
  CHECK(contains(refusal(d), "without an image"));
  d = good;
  d["b_to_a"]["vertex"][0] = -1;
  CHECK(contains(refusal(d), "b_to_a[0]: a point without an image"));
  d = good;
  d["a_to_b"]["vertex"][0] = -2;
  CHECK(contains(refusal(d), "vertex -2 out of range"));
  d = good;
  d["warnings"] = 3;
  CHECK(contains(refusal(d), "\"warnings\" is not an array"));
}
