// Tests of common/io/matches.h: pfc.matches written and read back whole
// (pairs, sides, unreachable distances, proposals), pfc.descriptors read with
// both geodesic units, and the refusals: another format or stage, indices out
// of range, a feature point in two pairs, inconsistent shapes.
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "io/matches.h"
#include "test_support.h"

namespace {

using pfc::json;
using pfc_test::error_of;
using pfc_test::slurp;
using pfc_test::spit;
using pfc_test::TempDir;

const double kInf = std::numeric_limits<double>::infinity();


bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// A side of n features at vertices 10, 20, ... with geodesics |i - j| * 0.5
// (the last feature unreachable from the others).
pfc::FeatureSide make_side(int n, const std::string& fingerprint, double scale) {
  pfc::FeatureSide s;
  s.mesh.n_vertices = 1000;
  s.mesh.n_faces = 1996;
  s.mesh.fingerprint = fingerprint;
  s.scale = scale;
  s.source = "side.desc.json";
  for (int i = 0; i < n; ++i)
    s.features.push_back({10 * (i + 1), i % 2 ? pfc::FeatureType::Max : pfc::FeatureType::Min, 0.25 * i, 0.125 * i});
  s.geodesics.resize(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      s.geodesics(i, j) = (i == n - 1) != (j == n - 1) ? kInf : 0.5 * std::abs(i - j);
  return s;
}

pfc::Matches make_matches() {
  pfc::Matches m;
  m.stage = "sigma2";
  m.a = make_side(5, "00000000000000aa", 1.5);
  m.b = make_side(4, "00000000000000bb", 2.25);
  m.pairs = {{{0, 1}, 0.125, pfc::PairOrigin::Assignment, 0.5},
             {{2, 0}, 0.25, pfc::PairOrigin::Assignment, 0.375},
             {{4, 3}, 0.5, pfc::PairOrigin::Assignment, 0.0}};
  m.rejected = {{{1, 2}, 0.75, pfc::PairOrigin::Assignment, 0.0625}};
  m.proposals = {m.pairs, {{{0, 1}, 0.125, pfc::PairOrigin::Assignment, 0.5}}};
  m.history = json{{"assign", {{"k", 3}}}, {"kernel", {{"tau", 0.75}}}};
  m.summary = json{{"n_pairs", 3}};
  return m;
}

pfc::Producer producer() {
  pfc::Producer p;
  p.tool = "pfc-kernel";
  p.argv = {"pfc-kernel", "in.json"};
  return p;
}

void check_same_side(const pfc::FeatureSide& got, const pfc::FeatureSide& want) {
  CHECK(got.mesh.n_vertices == want.mesh.n_vertices);
  CHECK(got.mesh.n_faces == want.mesh.n_faces);
  CHECK(got.mesh.fingerprint == want.mesh.fingerprint);
  CHECK(got.scale == want.scale);
  REQUIRE(got.features.size() == want.features.size());
  for (size_t i = 0; i < got.features.size(); ++i) {
    CHECK(got.features[i].vertex == want.features[i].vertex);
    CHECK(got.features[i].type == want.features[i].type);
    CHECK(got.features[i].value == want.features[i].value);
    CHECK(got.features[i].persistence == want.features[i].persistence);
  }
  REQUIRE(got.geodesics.rows() == want.geodesics.rows());
  REQUIRE(got.geodesics.cols() == want.geodesics.cols());
  CHECK(got.geodesics == want.geodesics);  // inf (unreachable) included
}

void check_same_pairs(const std::vector<pfc::MatchPair>& got, const std::vector<pfc::MatchPair>& want) {
  REQUIRE(got.size() == want.size());
  for (size_t i = 0; i < got.size(); ++i) {
    CHECK(got[i].pair.a == want[i].pair.a);
    CHECK(got[i].pair.b == want[i].pair.b);
    CHECK(got[i].cost == want[i].cost);
    CHECK(got[i].origin == want[i].origin);
    CHECK(got[i].score == want[i].score);
  }
}

// A pfc.descriptors document of 3 features (geodesics in mesh units).
json descriptors_doc() {
  pfc::MeshInfo mesh;
  mesh.n_vertices = 50;
  mesh.n_faces = 96;
  mesh.fingerprint = "0123456789abcdef";
  json doc = pfc::make_envelope("pfc.descriptors", 1, producer(), &mesh);
  doc["features"] = json::array({{{"vertex", 3}, {"type", "min"}, {"value", -1.5}, {"persistence", 0.5}},
                                 {{"vertex", 7}, {"type", "max"}, {"value", 2.0}, {"persistence", 1.0}},
                                 {{"vertex", 49}, {"type", "max"}, {"value", 0.5}, {"persistence", 0.25}}});
  doc["scale"] = 2.0;
  doc["vectors"] = json::array({{0.1, 0.2}, {0.3, 0.4}, {0.5, 0.6}});
  doc["geodesics"] = json::array({{0.0, 1.0, nullptr}, {1.0, 0.0, 3.0}, {nullptr, 3.0, 0.0}});
  return doc;
}

}  // namespace

TEST_CASE("matches: a pfc.matches file reads back as written", "[matches]") {
  TempDir dir;
  const std::string path = dir.path + "/s2.json";
  const pfc::Matches m = make_matches();
  pfc::write_matches(path, m, producer());
  const json doc = json::parse(slurp(path));
  CHECK(doc["format"] == "pfc.matches");
  CHECK(doc["stage"] == "sigma2");
  CHECK(doc["n_pairs"] == 3);
  CHECK(doc["pairs"][0]["vertex_a"] == 10);  // feature 0 of a
  CHECK(doc["pairs"][0]["vertex_b"] == 20);  // feature 1 of b
  CHECK(doc["pairs"][0]["type_b"] == "max");
  CHECK(doc["unmatched"]["a"] == json::array({1, 3}));
  CHECK(doc["unmatched"]["b"] == json::array({2}));
  CHECK(doc["sides"]["a"]["geodesics"][0][4].is_null());  // unreachable written as null
  const pfc::Matches back = pfc::read_matches(path, "sigma2");
  CHECK(back.stage == "sigma2");
  check_same_side(back.a, m.a);
  check_same_side(back.b, m.b);
  check_same_pairs(back.pairs, m.pairs);
  check_same_pairs(back.rejected, m.rejected);
  REQUIRE(back.proposals.size() == 2);
  check_same_pairs(back.proposals[1], m.proposals[1]);
  CHECK(back.history == m.history);
  // Any stage is accepted when none is asked for.
  CHECK(pfc::read_matches(path).pairs.size() == 3);
  // The summary is informative but read back (pfc-pair keeps pfc-complete's);
  // written again, the same bytes.
  CHECK(back.summary == m.summary);
  pfc::Matches again = back;
  pfc::write_matches(dir.path + "/again.json", again, producer());
  CHECK(slurp(dir.path + "/again.json") == slurp(path));
}

TEST_CASE("matches: a pfc.matches file with bad content is refused with its name", "[matches]") {
  TempDir dir;
  const std::string path = dir.path + "/s2.json";
  pfc::write_matches(path, make_matches(), producer());
  const json good = json::parse(slurp(path));
  auto refused = [&](const json& doc, const std::string& stage = "") {
    spit(path, doc.dump());
    return error_of([&] { pfc::read_matches(path, stage); });
  };
  CHECK(contains(refused(good, "sigma3"), "sigma2"));
  json other = good;
  other["format"] = "pfc.samples";
  CHECK(contains(refused(other), "pfc.samples"));
  json newer = good;
  newer["format_version"] = "2.0";
  CHECK(contains(refused(newer), "version"));
  json out_of_range = good;
  out_of_range["pairs"][1]["a"] = 5;  // a has 5 features
  std::string msg = refused(out_of_range);
  CHECK(contains(msg, path));
  CHECK(contains(msg, "(5, 0)"));
  json negative = good;
  negative["rejected"][0]["b"] = -1;
  CHECK_FALSE(refused(negative).empty());
  json twice = good;
  twice["pairs"][2]["b"] = 1;  // b's feature 1 is in pair 0 already
  CHECK(contains(refused(twice), "two pairs"));
  json proposal_twice = good;
  proposal_twice["proposals"][0][1]["a"] = 0;
  CHECK(contains(refused(proposal_twice), "twice"));
  json bad_stage = good;
  bad_stage["stage"] = "sigma4";
  CHECK(contains(refused(bad_stage), "sigma4"));
  json short_rows = good;
  short_rows["sides"]["b"]["geodesics"].erase(0);
  CHECK(contains(refused(short_rows), "geodesics"));
  json bad_origin = good;
  bad_origin["pairs"][0]["origin"] = "guess";
  CHECK(contains(refused(bad_origin), "guess"));
  json no_sides = good;
  no_sides.erase("sides");
  CHECK(contains(refused(no_sides), "sides"));
  // Unknown keys are ignored.
  json extra = good;
  extra["future"] = {1, 2, 3};
  extra["pairs"][0]["note"] = "x";
  extra["sides"]["a"]["colour"] = "red";
  CHECK(refused(extra).empty());
  CHECK(pfc::read_matches(path).pairs.size() == 3);
}

TEST_CASE("matches: pfc.descriptors is read in mesh or scale units", "[matches]") {
  TempDir dir;
  const std::string path = dir.path + "/a.desc.json";
  json doc = descriptors_doc();
  pfc::write_document(path, doc);
  const pfc::Descriptors d = pfc::read_descriptors(path);
  CHECK(d.side.mesh.fingerprint == "0123456789abcdef");
  CHECK(d.side.mesh.n_vertices == 50);
  CHECK(d.side.scale == 2.0);
  REQUIRE(d.side.features.size() == 3);
  CHECK(d.side.features[1].vertex == 7);
  CHECK(d.side.features[1].type == pfc::FeatureType::Max);
  CHECK(d.side.features[0].value == -1.5);
  CHECK(d.side.features[2].persistence == 0.25);
  REQUIRE(d.vectors.size() == 3);
  CHECK(d.vectors[2] == std::vector<double>{0.5, 0.6});
  CHECK(d.side.geodesics(1, 2) == 3.0);
  CHECK(d.side.geodesics(0, 2) == kInf);
  CHECK(d.side.bearings.size() == 0);
  // In units of s: multiplied by s on reading.
  doc["geodesics_unit"] = "scale";
  pfc::write_document(path, doc);
  const pfc::Descriptors s = pfc::read_descriptors(path);
  CHECK(s.side.geodesics(1, 2) == 6.0);
  CHECK(s.side.geodesics(0, 1) == 2.0);
  CHECK(s.side.geodesics(0, 2) == kInf);
  // From stdin.
  pfc_test::StdinFrom in(slurp(path));
  CHECK(pfc::read_descriptors("-").side.features.size() == 3);
}

TEST_CASE("matches: pfc.descriptors with inconsistent content is refused", "[matches]") {
  TempDir dir;
  const std::string path = dir.path + "/a.desc.json";
  auto refused = [&](const json& doc) {
    pfc::write_document(path, doc);
    return error_of([&] { pfc::read_descriptors(path); });
  };
  CHECK(refused(descriptors_doc()).empty());
  json few_vectors = descriptors_doc();
  few_vectors["vectors"].erase(0);
  CHECK(contains(refused(few_vectors), "vectors"));
  json ragged = descriptors_doc();
  ragged["vectors"][1] = {0.3};
  CHECK(contains(refused(ragged), "lengths"));
  json vertex = descriptors_doc();
  vertex["features"][2]["vertex"] = 50;  // the mesh has 50 vertices
  CHECK(contains(refused(vertex), "vertex 50"));
  json scale = descriptors_doc();
  scale["scale"] = 0.0;
  CHECK(contains(refused(scale), "scale"));
  json unit = descriptors_doc();
  unit["geodesics_unit"] = "inches";
  CHECK(contains(refused(unit), "inches"));
  json type = descriptors_doc();
  type["features"][0]["type"] = "saddle";
  CHECK(contains(refused(type), "saddle"));
  json square = descriptors_doc();
  square["geodesics"][1] = {1.0, 0.0};
  CHECK(contains(refused(square), "geodesics"));
  json wrong = descriptors_doc();
  wrong["format"] = "pfc.matches";
  const std::string msg = refused(wrong);
  CHECK(contains(msg, path));
  CHECK(contains(msg, "pfc.descriptors"));
}

TEST_CASE("matches: feature types by name", "[matches]") {
  CHECK(pfc::to_string(pfc::FeatureType::Min) == "min");
  CHECK(pfc::to_string(pfc::FeatureType::Max) == "max");
  CHECK(pfc::parse_feature_type("max") == pfc::FeatureType::Max);
  CHECK(pfc::parse_feature_type("minimum") == pfc::FeatureType::Min);
  CHECK_THROWS_AS(pfc::parse_feature_type("saddle"), pfc::Error);
}
