// Messy meshes, as scans come (a surface plus islands and stray vertices;
// two bodies): what pfc-features keeps, the warnings pfc-assign makes, their
// way through pfc-kernel and pfc-complete into correspondences.json, and the
// whole pipeline on such pairs.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "geometry/components.h"
#include "geometry/curvature.h"
#include "geometry/sample.h"
#include "geometry/smooth.h"
#include "io/matches.h"
#include "io/mesh_io.h"
#include "matching/assign.h"
#include "matching/features.h"
#include "synthetic/shape.h"
#include "stages/messy_mesh.h"
#include "test_support.h"

namespace {

using pfc::Mesh;
using pfc_test::MessyParams;

std::string temp_dir(const std::string& tag) {
  std::string t = "/tmp/pfc-messy-" + tag + "-" + std::to_string(::getpid());
  std::system(("rm -rf " + t + " && mkdir -p " + t).c_str());
  return t;
}

int run_match(const std::string& a, const std::string& b, const std::string& out, const std::string& extra) {
  const std::string cmd = std::string("make -s -f ") + PFC_SOURCE_DIR + "/pipelines/match.mk BIN=" + PFC_BIN_DIR +
                          " A=" + a + " B=" + b + " OUT=" + out + " RENDER=0 " + extra + " -j2 >" + out +
                          "/make.log 2>&1";
  return std::system(cmd.c_str());
}

nlohmann::json load(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  return nlohmann::json::parse(in);
}

pfc::ComponentSummary summary_of(const Mesh& mesh) { return pfc::restrict_to_largest_component(mesh).summary; }

}  // namespace

TEST_CASE("messy: pfc-features leaves out feature points and samples off the largest component") {
  const Mesh surface = pfc::make_creature(0, 3);
  MessyParams mp;
  mp.debris_first = true;
  const Mesh messy = pfc_test::add_debris(surface, mp);
  const int offset = pfc_test::surface_offset(mp);
  // Feature points and samples of the clean surface, plus some on debris.
  const std::vector<int> clean_features{5, 100, 400, 7};
  pfc::SampleParams sp;
  sp.count = 64;
  const pfc::SampleResult clean_samples = pfc::run_sample(surface, sp);
  std::vector<int> features{0, 5 + offset, 1000 + 3, 100 + offset, 400 + offset, 7 + offset};  // stray, island
  pfc::SampleResult samples = clean_samples;
  for (int& v : samples.samples) v += offset;
  samples.samples.insert(samples.samples.begin() + 3, 1000 + 10);  // an island vertex
  samples.samples.push_back(2);                                    // a stray vertex
  pfc::FeaturesParams fp;
  fp.threads = 1;
  const pfc::FeaturesResult clean = pfc::run_features(surface, clean_features, clean_samples, fp);
  const pfc::FeaturesResult r = pfc::run_features(messy, features, samples, fp);
  CHECK(clean.n_ignored_features == 0);
  CHECK(r.n_ignored_features == 2);
  CHECK(r.n_ignored_samples == 2);
  CHECK(r.feature_index == std::vector<int>{1, 3, 4, 5});
  CHECK(r.components.n_components == 31);
  // s is that of the surface alone, and the descriptors are the clean ones.
  CHECK(r.descriptors.scale == Approx(clean.descriptors.scale).epsilon(1e-12));
  REQUIRE(r.descriptors.vectors.size() == clean.descriptors.vectors.size());
  for (size_t i = 0; i < r.descriptors.vectors.size(); ++i)
    for (size_t k = 0; k < r.descriptors.vectors[i].size(); ++k)
      CHECK(r.descriptors.vectors[i][k] == Approx(clean.descriptors.vectors[i][k]).epsilon(1e-12));
  for (size_t i = 0; i < r.descriptors.geodesics.size(); ++i)
    for (size_t j = 0; j < r.descriptors.geodesics.size(); ++j)
      CHECK(std::isfinite(r.descriptors.geodesics[i][j]));
  // No sample on the kept component: refused.
  pfc::SampleResult debris_only;
  debris_only.samples = {1000 + 10, 2};
  debris_only.source = "x.samples.json";
  CHECK(pfc_test::error_of([&] { pfc::run_features(messy, features, debris_only, fp); })
            .find("no sample lies on the mesh's largest component") != std::string::npos);
}

TEST_CASE("messy: pfc-assign warns of ignored debris (a note) and of a large ignored component (untrusted)") {
  const Mesh surface = pfc::make_creature(0, 3);
  const pfc::ComponentSummary clean = summary_of(surface);
  const pfc::ComponentSummary messy = summary_of(pfc_test::add_debris(surface, MessyParams{}));
  const pfc::ComponentSummary two = summary_of(pfc_test::two_bodies(surface, 0.5));  // the second: 25 % of the area
  CHECK(pfc::component_warnings(clean, clean).empty());
  CHECK(pfc::component_warnings(std::nullopt, std::nullopt).empty());
  const pfc::json w = pfc::component_warnings(messy, clean);
  REQUIRE(w.size() == 1);
  CHECK(w[0]["code"] == "components_ignored");
  CHECK(w[0]["mesh"] == "a");
  CHECK(w[0]["severity"] == "note");
  CHECK(w[0]["n_components"] == 31);
  CHECK(w[0]["n_stray_vertices"] == 1000);
  CHECK(w[0]["message"].get<std::string>().find("30 other components and 1000 vertices without faces ignored") !=
        std::string::npos);
  CHECK(pfc::count_untrusted(w) == 0);
  const pfc::json w2 = pfc::component_warnings(clean, two);
  REQUIRE(w2.size() == 2);
  CHECK(w2[0]["mesh"] == "b");
  CHECK(w2[1]["code"] == "large_component_ignored");
  CHECK(w2[1]["severity"] == "untrusted");
  CHECK(w2[1]["largest_ignored_ratio"].get<double>() == Approx(0.25));
  CHECK(w2[1]["threshold"].get<double>() == pfc::kLargeComponentRatio);
  CHECK(w2[1]["message"].get<std::string>().find("may not be trusted") != std::string::npos);
  CHECK(pfc::count_untrusted(w2) == 1);
  // The threshold is a ratio of areas: a second body of 9 % of the area is debris to it.
  CHECK(pfc::count_untrusted(pfc::component_warnings(summary_of(pfc_test::two_bodies(surface, 0.3)), clean)) == 0);
  CHECK(pfc::count_untrusted(pfc::component_warnings(summary_of(pfc_test::two_bodies(surface, 0.32)), clean)) == 1);
}

TEST_CASE("messy: warnings survive a pfc.matches round trip and are absent when there are none") {
  pfc::Matches m;
  m.stage = "sigma3";
  const std::string dir = temp_dir("roundtrip");
  pfc::Producer producer;
  producer.tool = "test";
  pfc::write_matches(dir + "/clean.json", m, producer);
  CHECK_FALSE(load(dir + "/clean.json").contains("warnings"));
  CHECK(pfc::read_matches(dir + "/clean.json").warnings.empty());
  m.warnings = pfc::component_warnings(std::nullopt, summary_of(pfc_test::two_bodies(pfc::make_creature(0, 3))));
  REQUIRE(m.warnings.size() == 2);
  pfc::write_matches(dir + "/messy.json", m, producer);
  CHECK(pfc::read_matches(dir + "/messy.json").warnings == m.warnings);
  // A malformed warnings entry is refused with a clear message.
  nlohmann::json doc = load(dir + "/messy.json");
  doc["warnings"] = nlohmann::json::array({42});
  pfc_test::spit(dir + "/bad.json", doc.dump());
  CHECK(pfc_test::error_of([&] { pfc::read_matches(dir + "/bad.json"); }).find("a warning is not an object") !=
        std::string::npos);
  std::system(("rm -rf " + dir).c_str());
}

TEST_CASE("messy: pfc-smooth and pfc-curvature on islands, 1-2 face scraps and stray vertices") {
  const Mesh surface = pfc::make_creature(0, 5);
  const Mesh messy = pfc_test::add_debris(surface, MessyParams{});
  // The noise estimate is a median over interior vertices: debris does not move it much.
  const double clean_noise = pfc::estimate_noise(surface), messy_noise = pfc::estimate_noise(messy);
  CHECK(std::fabs(messy_noise - clean_noise) < 0.2 * clean_noise + 1e-3);
  // Spike removal moves no vertex of the surface (nor a stray one); smoothing keeps stray vertices.
  Mesh m = messy;
  pfc::SmoothParams sp;
  pfc::remove_spikes(m, sp);
  for (int v = 0; v < static_cast<int>(surface.n_vertices()); ++v)
    CHECK(m.point(Mesh::VertexHandle(v)) == messy.point(Mesh::VertexHandle(v)));
  const Mesh smoothed = pfc::taubin_smooth(messy, sp);
  for (auto v : messy.vertices())
    if (messy.is_isolated(v)) CHECK(smoothed.point(v) == messy.point(v));
  // Curvature: finite everywhere, 0 at stray vertices; on the surface close to the clean one's
  // (the radius is a fraction of sqrt(total area), debris adds a little area).
  const pfc::CurvatureResult kc = pfc::compute_curvature(surface);
  const pfc::CurvatureResult km = pfc::compute_curvature(messy);
  for (auto v : messy.vertices()) {
    REQUIRE(std::isfinite(km.gauss[v.idx()]));
    if (messy.is_isolated(v)) CHECK(km.gauss[v.idx()] == 0);
  }
  CHECK(km.area > kc.area);
  CHECK(km.area < 1.05 * kc.area);
}

TEST_CASE("messy: a surface with islands and stray vertices matches as the clean pair, with a note",
          "[pipeline]") {
  const std::string out = temp_dir("islands");
  MessyParams mp;
  mp.debris_first = true;  // the surface is not first in the files
  const Mesh a = pfc_test::add_debris(pfc::make_creature(0, 5), mp);
  mp.seed = 2;  // other debris in the other scan
  const Mesh b = pfc_test::add_debris(pfc::make_creature(2, 5), mp);
  const int offset = pfc_test::surface_offset(mp), ns = static_cast<int>(pfc::make_creature(0, 5).n_vertices());
  pfc::write_mesh(out + "/a.off", a);
  pfc::write_mesh(out + "/b.off", b);
  REQUIRE(run_match(out + "/a.off", out + "/b.off", out, "EVALUATE=1") == 0);
  for (const char* f : {"a.crit.json", "a.pers.json", "a.samples.json", "a.desc.json"}) {
    INFO(f);
    const auto doc = load(out + "/" + f);
    REQUIRE(doc.contains("mesh_components"));
    CHECK(doc["mesh_components"]["n"] == 31);
    CHECK(doc["mesh_components"]["n_stray_vertices"] == 1000);
    CHECK(doc["mesh_components"]["kept_lowest_vertex"] == offset);
  }
  const auto c = load(out + "/correspondences.json");
  REQUIRE(c.contains("warnings"));
  REQUIRE(c["warnings"].size() == 2);
  CHECK(c["warnings"][0]["mesh"] == "a");
  CHECK(c["warnings"][1]["mesh"] == "b");
  CHECK(pfc::count_untrusted(c["warnings"]) == 0);
  for (const auto& p : c["pairs"])
    for (const char* side : {"vertex_a", "vertex_b"}) {
      CHECK(p[side].get<int>() >= offset);
      CHECK(p[side].get<int>() < offset + ns);
    }
  const auto e = load(out + "/evaluation.json");
  INFO(e.dump());
  CHECK(e["warnings"] == c["warnings"]);
  CHECK(e["diameter_estimate"]["start"] == offset);  // d_g measured on the surface, not on debris
  CHECK(e["n_correspondences"].get<int>() >= 5);
  CHECK(e["C"].get<double>() <= 0.05);
  // pfc-info shows the warnings, first.
  const pfc_test::RunResult info =
      pfc_test::run({pfc_test::bin("info"), out + "/correspondences.json"}, out, 120, out + "/info.txt");
  CHECK(info.code == 0);
  const std::string text = pfc_test::slurp(out + "/info.txt");
  CHECK(text.find("warning (note): mesh a: only its largest component") != std::string::npos);
  CHECK(text.find("warning (note): mesh a: only its largest component") < text.find("pairs:"));
  std::system(("rm -rf " + out).c_str());
}

TEST_CASE("messy: two bodies are matched on the largest and the result says it may not be trusted",
          "[pipeline]") {
  const std::string out = temp_dir("bodies");
  pfc::write_mesh(out + "/a.off", pfc_test::two_bodies(pfc::make_creature(0, 5), 0.9));
  pfc::write_mesh(out + "/b.off", pfc_test::two_bodies(pfc::make_creature(2, 5), 0.9));
  const int ns = static_cast<int>(pfc::make_creature(0, 5).n_vertices());
  REQUIRE(run_match(out + "/a.off", out + "/b.off", out, "EVALUATE=1") == 0);
  const auto c = load(out + "/correspondences.json");
  REQUIRE(c.contains("warnings"));
  CHECK(pfc::count_untrusted(c["warnings"]) == 2);  // both sides
  for (const auto& p : c["pairs"]) {
    CHECK(p["vertex_a"].get<int>() < ns);  // the first body (the larger)
    CHECK(p["vertex_b"].get<int>() < ns);
  }
  CHECK(load(out + "/sigma1.json")["warnings"] == c["warnings"]);
  CHECK(load(out + "/sigma2.json")["warnings"] == c["warnings"]);
  // pfc-complete says so on stderr even under -q; pfc-evaluate and pfc-info too.
  const pfc_test::RunResult r =
      pfc_test::run({pfc_test::bin("complete"), "-q", out + "/sigma2.json", "-o", out + "/again.json"}, out);
  CHECK(r.code == 0);
  CHECK(r.err.find("pfc-complete: warning: mesh a: an ignored component has 81 % of the matched one's area") !=
        std::string::npos);
  CHECK(r.err.find("may not be trusted") != std::string::npos);
  CHECK(load(out + "/again.json")["pairs"] == load(out + "/sigma3.json")["pairs"]);  // pfc-complete's, before pfc-pair
  CHECK(load(out + "/again.json")["warnings"] == c["warnings"]);
  const pfc_test::RunResult ev = pfc_test::run(
      {pfc_test::bin("evaluate"), out + "/correspondences.json", "--mesh-a", out + "/a.off", "-o", out + "/ev.json"},
      out);
  CHECK(ev.code == 0);
  CHECK(ev.err.find("pfc-evaluate: warning: mesh b: an ignored component") != std::string::npos);
  CHECK(load(out + "/ev.json")["warnings"] == c["warnings"]);
  pfc_test::run({pfc_test::bin("info"), out + "/correspondences.json"}, out, 120, out + "/info.txt");
  CHECK(pfc_test::slurp(out + "/info.txt").find("warning (untrusted): mesh a: an ignored component") !=
        std::string::npos);
  std::system(("rm -rf " + out).c_str());
}

// Not a test: writes the measured messy pair (README, "Messy meshes") into
// $PFC_MESSY_OUT: clean.0.off / clean.2.off (pfc-shape's creature, 40,962
// vertices, poses 0 and 2: ground truth the identity) and messy.0.off /
// messy.2.off (the same with 30 islands and 1,000 stray vertices, debris
// first or, with PFC_MESSY_LAST=1, after the surface; other debris in each pose).
TEST_CASE("messy: write the measured pair", "[.measure]") {
  const char* dir = std::getenv("PFC_MESSY_OUT");
  if (dir == nullptr) {
    WARN("set PFC_MESSY_OUT to the directory to write the pair into");
    return;
  }
  MessyParams mp;
  mp.debris_first = std::getenv("PFC_MESSY_LAST") == nullptr;
  for (int pose : {0, 2}) {
    const Mesh surface = pfc::make_creature(pose, 6);
    mp.seed = 1 + static_cast<unsigned>(pose);
    pfc::write_mesh(std::string(dir) + "/clean." + std::to_string(pose) + ".off", surface);
    pfc::write_mesh(std::string(dir) + "/messy." + std::to_string(pose) + ".off", pfc_test::add_debris(surface, mp));
  }
}
