// pfc-pair as a user meets it: --help, a bad flag or a missing option (2), a
// missing file (1, one line), the same bytes from stdin as from a file; and
// on the creature pair (true map the identity) the features that Σ3 left
// unmatched paired through pfc-dense's map, each with its true partner.
#include <cstdlib>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "io/matches.h"
#include "io/mesh_io.h"
#include "synthetic/shape.h"
#include "test_support.h"

namespace {

using pfc_test::run;
using pfc_test::slurp;
using pfc_test::TempDir;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("pfc-pair: usage, refusals, stdin, and the creature's unmatched features paired", "[stages][pair]") {
  TempDir dir;
  const std::string d = dir.path;
  const pfc::Mesh a = pfc::make_creature(0, 3), b = pfc::make_creature(1, 3);
  pfc::write_mesh(d + "/a.off", a);
  pfc::write_mesh(d + "/b.off", b);
  // 48 vertices spread over the shape are features of both meshes; Σ3 pairs
  // the first 12 with their true partners (the same vertex), the rest are left
  // unmatched.
  pfc::Matches m;
  m.stage = "sigma3";
  m.a.mesh = pfc::mesh_info(a);
  m.b.mesh = pfc::mesh_info(b);
  const int n = static_cast<int>(a.n_vertices()), count = 48;
  for (int i = 0; i < count; ++i) {
    const int v = static_cast<int>((static_cast<long>(i) * 7919) % n);
    m.a.features.push_back({v, pfc::FeatureType::Max, 0, 0});
    m.b.features.push_back({v, pfc::FeatureType::Max, 0, 0});
    if (i < 12) m.pairs.push_back({{i, i}, 0, pfc::PairOrigin::Completion, -1});
  }
  m.a.geodesics = Eigen::MatrixXd::Zero(count, count);
  m.b.geodesics = Eigen::MatrixXd::Zero(count, count);
  m.summary = pfc::json{{"n_pairs", 12}, {"orientation", {{"kept", "direct"}, {"margin", 0.5}}}};
  pfc::write_matches(d + "/s3.json", m, {"test", {}, pfc::json::object()});
  REQUIRE(run({pfc_test::bin("dense"), "-q", "s3.json", "--mesh-a", "a.off", "--mesh-b", "b.off", "--k-end", "60",
               "-o", "map.json"}, d).code == 0);

  const std::string exe = pfc_test::bin("pair");
  CHECK(run({exe, "--help"}, d).code == 0);
  CHECK(run({exe, "--bogus"}, d).code == 2);
  CHECK(run({exe, "s3.json", "--mesh-a", "a.off", "--mesh-b", "b.off"}, d).code == 2);  // --map missing
  CHECK(run({exe, "s3.json", "--map", "map.json", "--mesh-a", "a.off", "--mesh-b", "b.off", "--radius", "0"}, d).code == 2);
  auto r = run({exe, "s3.json", "--map", "missing.json", "--mesh-a", "a.off", "--mesh-b", "b.off", "-o", "p.json"}, d);
  CHECK(r.code == 1);
  CHECK(contains(r.err, "pfc-pair: error: "));
  CHECK(contains(r.err, "missing.json"));
  CHECK(pfc_test::lines_of(r.err).size() == 1);
  CHECK_FALSE(pfc_test::fs::exists(d + "/p.json"));

  r = run({exe, "-q", "s3.json", "--map", "map.json", "--mesh-a", "a.off", "--mesh-b", "b.off", "-o", "p.json"}, d);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const pfc::Matches p = pfc::read_matches(d + "/p.json", "sigma3");
  REQUIRE(p.pairs.size() > m.pairs.size());
  const int added = static_cast<int>(p.pairs.size() - m.pairs.size());
  int right = 0;
  for (size_t i = m.pairs.size(); i < p.pairs.size(); ++i) {
    CHECK(p.pairs[i].origin == pfc::PairOrigin::Dense);
    if (p.pairs[i].pair.a == p.pairs[i].pair.b) ++right;
  }
  INFO(added << " pairs added, " << right << " with their true partner");
  // Measured: all 36 unmatched features added, all right (k_end 60).
  CHECK(added >= 30);
  CHECK(right == added);
  const pfc::json doc = pfc::json::parse(slurp(d + "/p.json"));
  CHECK(doc["summary"]["map_pairs"]["n_added"] == added);
  CHECK(doc["history"].contains("pair"));
  CHECK(doc["summary"]["n_pairs"] == p.pairs.size());
  CHECK(doc["summary"]["orientation"]["kept"] == "direct");  // pfc-complete's record, kept
  CHECK(doc["unmatched"]["a"].size() == static_cast<size_t>(count) - p.pairs.size());

  // From stdin: the same document.
  const std::string piped =
      std::string("cd ") + d + " && " + exe + " - --map map.json --mesh-a a.off --mesh-b b.off -q < s3.json > q.json";
  REQUIRE(std::system(piped.c_str()) == 0);
  pfc::json piped_doc = pfc::json::parse(slurp(d + "/q.json")), file_doc = doc;
  piped_doc.erase("producer");  // argv differs
  file_doc.erase("producer");
  CHECK(piped_doc == file_doc);
}
