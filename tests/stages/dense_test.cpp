// pfc-dense as a user meets it: --help, a bad flag (2), a missing file and
// meshes the matches were not made on (1, one line, no file left), stdin
// equal to a file input, --text; and one real pair (tosca_5k cat0 against
// cat2 through pipelines/match.mk) checked against its ground truth.
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "io/map.h"
#include "io/matches.h"
#include "io/mesh_io.h"
#include "io/vertex_map.h"
#include "synthetic/shape.h"
#include "test_support.h"

namespace {

using pfc_test::run;
using pfc_test::slurp;
using pfc_test::TempDir;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// A Σ3 file pairing vertex v of a with vertex v of b for `count` spread-out vertices.
void write_identity_sigma3(const std::string& path, const pfc::Mesh& a, const pfc::Mesh& b, int count) {
  pfc::Matches m;
  m.stage = "sigma3";
  m.a.mesh = pfc::mesh_info(a);
  m.b.mesh = pfc::mesh_info(b);
  const int n = static_cast<int>(a.n_vertices());
  for (int i = 0; i < count; ++i) {
    const int v = static_cast<int>((static_cast<long>(i) * 7919) % n);
    m.a.features.push_back({v, pfc::FeatureType::Max, 0, 0});
    m.b.features.push_back({v, pfc::FeatureType::Max, 0, 0});
    m.pairs.push_back({{i, i}, 0, pfc::PairOrigin::Assignment, -1});
  }
  m.a.geodesics = Eigen::MatrixXd::Zero(count, count);
  m.b.geodesics = Eigen::MatrixXd::Zero(count, count);
  pfc::write_matches(path, m, {"test", {}, pfc::json::object()});
}

}  // namespace

TEST_CASE("pfc-dense: help, usage errors, refusals, stdin, --text", "[stages][dense]") {
  TempDir dir;
  const std::string d = dir.path;
  const pfc::Mesh a = pfc::make_creature(0, 3), b = pfc::make_creature(1, 3);
  pfc::write_mesh(d + "/a.off", a);
  pfc::write_mesh(d + "/b.off", b);
  pfc::write_mesh(d + "/c.off", pfc::make_creature(2, 3));
  write_identity_sigma3(d + "/s3.json", a, b, 10);
  const std::string exe = pfc_test::bin("dense");
  CHECK(run({exe, "--help"}, d).code == 0);
  CHECK(run({exe, "--bogus"}, d).code == 2);
  CHECK(run({exe, "s3.json", "--mesh-a", "a.off"}, d).code == 2);  // --mesh-b missing
  auto r = run({exe, "missing.json", "--mesh-a", "a.off", "--mesh-b", "b.off", "-o", "m.json"}, d);
  CHECK(r.code == 1);
  CHECK(contains(r.err, "pfc-dense: error: "));
  CHECK(pfc_test::lines_of(r.err).size() == 1);
  // Another mesh b: refused, no output, no temporary left.
  r = run({exe, "s3.json", "--mesh-a", "a.off", "--mesh-b", "c.off", "-o", "m.json", "--text", "m.txt"}, d);
  CHECK(r.code == 1);
  CHECK(contains(r.err, "was made for another mesh"));
  CHECK(pfc_test::lines_of(r.err).size() == 1);
  CHECK_FALSE(pfc_test::fs::exists(d + "/m.json"));
  CHECK_FALSE(pfc_test::fs::exists(d + "/m.txt"));
  CHECK_FALSE(pfc_test::tmp_left(d));
  // Too few pairs for --min-pairs.
  r = run({exe, "s3.json", "--mesh-a", "a.off", "--mesh-b", "b.off", "--min-pairs", "11", "-o", "m.json"}, d);
  CHECK(r.code == 1);
  CHECK(contains(r.err, "10 correspondences, the dense map needs at least 11"));
  // A good run, from a file and from stdin: the same bytes; --text is A's vertex map.
  const std::vector<std::string> common{"--mesh-a", "a.off", "--mesh-b", "b.off", "--k-end", "40", "-q"};
  std::vector<std::string> args{exe, "s3.json", "-o", "m.json", "--text", "m.txt"};
  args.insert(args.end(), common.begin(), common.end());
  r = run(args, d);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const pfc::DenseMap map = pfc::read_map(d + "/m.json");
  CHECK(map.a_to_b.size() == a.n_vertices());
  CHECK(map.orientation == "direct");
  const std::vector<int> text = pfc::read_vertex_map(d + "/m.txt", static_cast<int>(a.n_vertices()),
                                                     static_cast<int>(b.n_vertices()));
  bool same = true;
  for (size_t i = 0; i < text.size(); ++i) same = same && text[i] == map.a_to_b[i].vertex;
  CHECK(same);
  const std::string piped = std::string("cd ") + d + " && " + exe + " - --mesh-a a.off --mesh-b b.off --k-end 40 -q < s3.json > p.json";
  REQUIRE(std::system(piped.c_str()) == 0);
  pfc::json piped_doc = pfc::json::parse(slurp(d + "/p.json")), file_doc = pfc::json::parse(slurp(d + "/m.json"));
  piped_doc.erase("producer");  // argv differs
  file_doc.erase("producer");
  CHECK(piped_doc == file_doc);
}

TEST_CASE("pfc-dense: tosca_5k cat0 -> cat2 through match.mk, dense error against the truth", "[stages][dense][slow]") {
  const std::string data = pfc_test::data_path("tosca_5k/");
  if (!pfc_test::data_available({data + "cat0.off", data + "cat2.off", data + "cat2.truth.txt"})) return;
  TempDir dir;
  const std::string cmd = std::string("make -s -f ") + PFC_SOURCE_DIR + "/pipelines/match.mk BIN=" + PFC_BIN_DIR +
                          " A=" + data + "cat0.off B=" + data + "cat2.off OUT=" + dir.path +
                          " RENDER=0 -j2 >" + dir.path + "/make.log 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const pfc::DenseMap map = pfc::read_map(dir.path + "/map.json");
  CHECK(map.orientation == "direct");
  // The stages read the smoothed meshes, whose vertex ids are those of the inputs.
  const pfc::Mesh a = pfc::read_mesh(data + "cat0.off");
  const std::vector<int> truth = pfc::read_vertex_map(data + "cat2.truth.txt", map.b.n_vertices, map.a.n_vertices);
  const std::vector<pfc::Mesh::Point> p = pfc::mesh_points(a);
  pfc::Mesh::Point lo = p[0], hi = p[0];
  for (const auto& x : p) lo.minimize(x), hi.maximize(x);
  double sum = 0;
  int n = 0;
  for (size_t v = 0; v < p.size(); ++v) {
    const int t = truth[static_cast<size_t>(map.a_to_b[v].vertex)];
    if (t < 0) continue;
    sum += (p[v] - p[static_cast<size_t>(t)]).norm();
    ++n;
  }
  const double mean = sum / n / (hi - lo).norm();  // Euclidean, / bounding-box diagonal
  INFO("mean Euclidean error / diagonal " << mean);
  // Measured 0.016 (Σ3 has 15 pairs, all on the head: the hard case); 0.025
  // with each direction's ZoomOut on its own (--no-bijective --k-end 60), 0.059
  // without the feature pairs the map adds as well (--augment-rounds 0).
  CHECK(mean < 0.021);
}
