// The match pipeline end to end, as a user runs it (make -f pipelines/match.mk).
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "test_support.h"

namespace {

std::string temp_dir(const std::string& tag) {
  std::string t = "/tmp/pfc-pipeline-" + tag + "-" + std::to_string(::getpid());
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

using pfc_test::data_available;

}  // namespace

TEST_CASE("pipeline: horse0 against horse14 end to end, C and correspondences", "[pipeline][slow]") {
  const std::string data = pfc_test::data_path("tosca/");
  if (!data_available(data + "horse0.off")) return;
  const std::string out = temp_dir("horse");
  REQUIRE(run_match(data + "horse0.off", data + "horse14.off", out, "SYM=" + data + "horse.sym.txt") == 0);
  const auto e = load(out + "/evaluation.json");
  INFO(e.dump());
  CHECK(e["n_correspondences"].get<int>() >= 15);
  CHECK(e["C"].get<double>() <= 0.03);
  CHECK(e["n_correct"].get<int>() + e["n_symmetric"].get<int>() >= 0.9 * e["n_correspondences"].get<int>());
  // The kernel proposes other kernels; the completion tried them and says
  // which won; without selection it completes Σ2 itself.
  const auto s2 = load(out + "/sigma2.json");
  REQUIRE(s2.contains("proposals"));
  CHECK(s2["proposals"].size() >= 2);
  const auto s3 = load(out + "/correspondences.json");
  CHECK(s3["summary"]["kernels_tried"].get<int>() >= 2);
  CHECK(s3["summary"]["verified_sizes"].size() == s3["summary"]["kernels_tried"].get<size_t>());
  CHECK(s3["summary"]["n_pairs"].get<int>() == e["n_correspondences"].get<int>());
  // A verified result, at each side's own scale (the common one is tried
  // only when every kernel ends unverified).
  CHECK_FALSE(s3["summary"]["verification_floor"].get<bool>());
  CHECK(s3["summary"]["scale"] == "own");
  const std::string plain = std::string(PFC_BIN_DIR) + "/pfc-complete -q --no-select " + out + "/sigma2.json -o " +
                            out + "/plain.json";
  REQUIRE(std::system(plain.c_str()) == 0);
  const auto p3 = load(out + "/plain.json");
  CHECK(p3["summary"]["kernel_chosen"].get<int>() == 0);
  CHECK(p3["summary"]["kernels_tried"].get<int>() == 1);
  std::system(("rm -f " + out + "/plain.json").c_str());
  // A rerun with nothing changed does no work.
  const std::string again = std::string("make -q -f ") + PFC_SOURCE_DIR + "/pipelines/match.mk BIN=" + PFC_BIN_DIR +
                            " A=" + data + "horse0.off B=" + data + "horse14.off OUT=" + out +
                            " RENDER=0 SYM=" + data + "horse.sym.txt";
  CHECK(std::system(again.c_str()) == 0);
  std::system(("rm -rf " + out).c_str());
}

TEST_CASE("pipeline: cat0 against cat6 decimated to 5,000 vertices comes out unmirrored with --rejudge",
          "[pipeline][slow]") {
  // At 5,000 vertices the largest greedy kernel begins with two mirrored
  // pairs (left and right swapped), accepted before the orientation and
  // observer checks could judge them; pfc-kernel --rejudge judges a run's
  // first pairs against its whole kernel (without it: 2 of 28 symmetric).
  const std::string data = pfc_test::data_path("tosca/");
  if (!data_available(data + "cat0.off")) return;
  const std::string out = temp_dir("dec5000");
  const std::string remesh = std::string(PFC_BIN_DIR) + "/pfc-remesh ";
  REQUIRE(std::system((remesh + "decimate --vertices 5000 " + data + "cat0.off -o " + out + "/a.off --map " + out +
                       "/a.map --sym " + data + "cat.sym.txt --sym-out " + out + "/a.sym.txt")
                          .c_str()) == 0);
  REQUIRE(std::system((remesh + "transfer --like " + out + "/a.off --map " + out + "/a.map " + data + "cat6.off -o " +
                       out + "/b.off")
                          .c_str()) == 0);
  REQUIRE(run_match(out + "/a.off", out + "/b.off", out, "SYM=" + out + "/a.sym.txt KERNEL_FLAGS=--rejudge") == 0);
  const auto e = load(out + "/evaluation.json");
  INFO(e.dump());
  CHECK(e["n_correspondences"].get<int>() >= 15);
  CHECK(e["n_symmetric"].get<int>() == 0);
  CHECK(e["C"].get<double>() <= 0.01);
  CHECK(load(out + "/sigma2.json")["history"]["kernel"]["rejudge"] == true);
  std::system(("rm -rf " + out).c_str());
}

TEST_CASE("pipeline: the demo pair from pfc-shape matches with a small error", "[pipeline]") {
  const std::string out = temp_dir("demo");
  const std::string shape = std::string(PFC_BIN_DIR) + "/pfc-shape creature --subdivisions 5 --pose ";
  REQUIRE(std::system((shape + "0 -o " + out + "/c0.off").c_str()) == 0);
  REQUIRE(std::system((shape + "2 -o " + out + "/c2.off").c_str()) == 0);
  REQUIRE(run_match(out + "/c0.off", out + "/c2.off", out, "EVALUATE=1") == 0);
  const auto e = load(out + "/evaluation.json");
  INFO(e.dump());
  CHECK(e["n_correspondences"].get<int>() >= 5);
  CHECK(e["C"].get<double>() <= 0.05);
  std::system(("rm -rf " + out).c_str());
}

TEST_CASE("pipeline: the benchmark prints every stage with figures, and the scaling series runs", "[pipeline]") {
  // Smoke test of pipelines/benchmark.py on a small pfc-shape pair (it times,
  // it does not judge): every stage row is there with a positive wall time and
  // peak memory, the whole match was timed both ways, and the JSON agrees.
  const std::string out = temp_dir("bench");
  const std::string shape = std::string(PFC_BIN_DIR) + "/pfc-shape creature --subdivisions 3 --pose ";
  REQUIRE(std::system((shape + "0 -o " + out + "/crea0.off").c_str()) == 0);
  REQUIRE(std::system((shape + "1 -o " + out + "/crea1.off").c_str()) == 0);
  const std::string bench = std::string("python3 ") + PFC_SOURCE_DIR + "/pipelines/benchmark.py --bin " + PFC_BIN_DIR +
                            " --data " + out + " --out " + out + "/bench --runs 1 ";
  REQUIRE(std::system((bench + "pairs --pairs crea0--crea1 > " + out + "/pairs.md 2> " + out + "/pairs.log").c_str()) ==
          0);
  const auto report = load(out + "/bench/benchmark.json");
  REQUIRE(report["pairs"].size() == 1);
  const auto& pair = report["pairs"][0];
  CHECK(pair["stages"].size() == 18);  // 6 per mesh (smooth first), 6 for the pair (the dense map and pfc-pair among them)
  CHECK(pair["stages"][0]["stage"] == "smooth");
  bool dense = false, paired = false;
  for (const auto& s : pair["stages"]) dense = dense || s["stage"] == "dense", paired = paired || s["stage"] == "pair";
  CHECK(dense);
  CHECK(paired);
  for (const auto& s : pair["stages"]) {
    INFO(s.dump());
    CHECK(s["wall_1_thread"].get<double>() > 0);
    CHECK(s["wall_all_cores"].get<double>() > 0);
    CHECK(s["peak_mib"].get<double>() > 1);
  }
  CHECK(pair["whole"].size() == 2);
  for (const auto& [label, w] : pair["whole"].items()) CHECK(w["wall_median"].get<double>() > 0);
  // Two sizes of a resolution series: the original and one Loop level (about 4x the vertices).
  REQUIRE(std::system((bench + "scaling --pair crea0--crea1 --sizes orig loop1 > " + out + "/scaling.md 2> " + out +
                       "/scaling.log").c_str()) == 0);
  const auto scaling = load(out + "/bench/scaling/scaling.json");
  REQUIRE(scaling["rows"].size() == 2);
  const int n0 = scaling["rows"][0]["vertices"].get<int>(), n1 = scaling["rows"][1]["vertices"].get<int>();
  CHECK(n1 > 3 * n0);
  CHECK(n1 < 5 * n0);
  std::system(("rm -rf " + out).c_str());
}
