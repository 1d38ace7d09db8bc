// pfc-evaluate --map as a user meets it: the "dense" block of a good map, and
// a bad map, a map made for other meshes or a wrong --mesh-b refused with one
// line, exit 1 and no output file.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "io/info.h"
#include "io/map.h"
#include "io/mesh_io.h"
#include "test_support.h"

namespace {

using json = nlohmann::json;
using namespace pfc_test;

// A creature pair (same vertex ids: the truth is the identity) and its Σ3.
struct Pair {
  TempDir dir;
  bool ok = false;
  Pair() {
    make_creature_sigma3(dir.path);
    ok = true;
  }
  std::string path(const std::string& name) const { return dir.path + "/" + name; }
};

const Pair& pair() {
  static Pair p;
  return p;
}

// The identity map between a.off and b.off (vertex ids shared), or with `a_info`
// recorded as mesh a.
void write_identity_map(const Pair& p, const std::string& name, const pfc::MeshInfo* a_info = nullptr) {
  const pfc::Mesh a = pfc::read_mesh(p.path("a.off")), b = pfc::read_mesh(p.path("b.off"));
  pfc::DenseMap m;
  m.a = a_info ? *a_info : pfc::mesh_info(a);
  m.b = pfc::mesh_info(b);
  m.orientation = "direct";
  const auto tri = pfc::mesh_triangles(b);
  std::vector<pfc::SurfacePoint> of_vertex(b.n_vertices());
  for (size_t f = 0; f < tri.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      pfc::SurfacePoint sp{tri[f][k], static_cast<int>(f), {0, 0, 0}};
      sp.bary[k] = 1;
      of_vertex[tri[f][k]] = sp;
    }
  m.a_to_b = of_vertex;
  m.b_to_a = of_vertex;
  pfc::write_map(p.path(name), m, pfc::Producer{"test", {}, json::object()});
}

void check_refused(const RunResult& r, const std::string& dir, const std::string& where) {
  INFO("stderr: " << r.err);
  REQUIRE_FALSE(r.timed_out);
  CHECK(r.code == 1);
  const auto lines = lines_of(r.err);
  REQUIRE(lines.size() == 1);
  CHECK(lines[0].rfind("pfc-evaluate: error: ", 0) == 0);
  if (!where.empty()) CHECK(lines[0].find(where) != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/out.json"));
  CHECK_FALSE(tmp_left(dir));
}

}  // namespace

TEST_CASE("pfc-evaluate --map: the dense block of the identity map", "[evaluate][dense][cli]") {
  const Pair& p = pair();
  REQUIRE(p.ok);
  write_identity_map(p, "map.json");
  const RunResult r = run({bin("evaluate"), p.path("sigma3.json"), "--mesh-a", p.path("a.off"), "--map",
                           p.path("map.json"), "--mesh-b", p.path("b.off"), "--tear-threshold", "0.5", "-o",
                           p.path("out.json")},
                          p.dir.path);
  INFO("stderr: " << r.err);
  REQUIRE(r.code == 0);
  CHECK(r.err.find("dense:") != std::string::npos);
  const json doc = json::parse(slurp(p.path("out.json")));
  REQUIRE(doc.contains("dense"));
  const json& d = doc["dense"];
  CHECK(d["C"].get<double>() == 0.0);
  CHECK(d["orientation"] == "direct");
  CHECK(d["within_0.05"].get<double>() == 1.0);
  CHECK(d["coverage"].get<double>() == 1.0);
  CHECK(d["n_evaluated"].get<int>() > 0);
  CHECK(d["cumulative"].size() == 26);
  CHECK(d["subset"]["method"] == "all");
  // (162 vertices: edges are up to ~0.2 d_g long, so the threshold is 0.5 d_g here)
  CHECK(d["tearing"]["n_torn"].get<int>() == 0);
  CHECK(d["tearing"]["threshold"].get<double>() == 0.5);
  // Two poses of one creature, one vertex order: the identity truth, which
  // bends limbs and so changes some distances a little.
  REQUIRE(d.contains("truth_isometry"));
  CHECK(d["truth_isometry"]["n_sources"].get<int>() == 16);
  CHECK(d["truth_isometry"]["mean_relative"].get<double>() > 0);
  CHECK(d["truth_isometry"]["mean_relative"].get<double>() < 0.2);
  CHECK(doc["producer"]["params"]["map"] == p.path("map.json"));
  // pfc-info says it.
  CHECK(pfc::describe_file(p.path("out.json")).find("the truth changes distances by ") != std::string::npos);
  fs::remove(p.path("out.json"));
}

TEST_CASE("pfc-evaluate --map: bad maps are refused with one line", "[evaluate][dense][cli]") {
  const Pair& p = pair();
  REQUIRE(p.ok);
  const std::string d = p.dir.path;
  auto evaluate = [&](const std::string& map, const std::string& mesh_b) {
    std::vector<std::string> argv{bin("evaluate"), "-q", p.path("sigma3.json"), "--mesh-a", p.path("a.off"),
                                  "--map", map, "-o", p.path("out.json")};
    if (!mesh_b.empty()) {
      argv.push_back("--mesh-b");
      argv.push_back(mesh_b);
    }
    return run(argv, d);
  };
  SECTION("not a map") {
    spit(p.path("bad.json"), "{\"format\": \"pfc.map\", \"format_version\": \"1.0\", \"a_to_b\": 3}");
    check_refused(evaluate(p.path("bad.json"), ""), d, "bad.json");
  }
  SECTION("truncated") {
    write_identity_map(p, "map.json");
    const std::string text = slurp(p.path("map.json"));
    spit(p.path("cut.json"), text.substr(0, text.size() / 2));
    check_refused(evaluate(p.path("cut.json"), ""), d, "cut.json");
  }
  SECTION("made for another mesh a (fingerprint)") {
    const pfc::MeshInfo other = pfc::mesh_info(pfc::read_mesh(p.path("b.off")));
    write_identity_map(p, "other.json", &other);
    check_refused(evaluate(p.path("other.json"), ""), d, "other.json");
  }
  SECTION("a --mesh-b that is not the map's mesh b") {
    write_identity_map(p, "map.json");
    check_refused(evaluate(p.path("map.json"), p.path("a.off")), d, "map.json");
  }
  SECTION("--mesh-b without --map is a usage error") {
    const RunResult r = run({bin("evaluate"), "-q", p.path("sigma3.json"), "--mesh-a", p.path("a.off"), "--mesh-b",
                             p.path("b.off"), "-o", p.path("out.json")},
                            d);
    CHECK(r.code == 2);
    CHECK_FALSE(fs::exists(p.path("out.json")));
  }
}
