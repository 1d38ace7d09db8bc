// The match pipeline end to end, as a user runs it (make -f pipelines/match.mk).
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>
#include <unistd.h>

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

}  // namespace

TEST_CASE("pipeline: horse0 against horse14 end to end, C and correspondences", "[pipeline][slow]") {
  const std::string data = std::string(PFC_DATA_DIR) + "/tosca/";
  if (!std::ifstream(data + "horse0.off").good()) {
    const char* ci = std::getenv("CI");
    if (ci && std::string(ci) == "true") FAIL("TOSCA data missing in CI: " << data);
    WARN("TOSCA data missing, skipped");
    return;
  }
  const std::string out = temp_dir("horse");
  REQUIRE(run_match(data + "horse0.off", data + "horse14.off", out, "SYM=" + data + "horse.sym.txt") == 0);
  const auto e = load(out + "/evaluation.json");
  INFO(e.dump());
  CHECK(e["n_correspondences"].get<int>() >= 15);
  CHECK(e["C"].get<double>() <= 0.03);
  CHECK(e["n_correct"].get<int>() + e["n_symmetric"].get<int>() >= 0.9 * e["n_correspondences"].get<int>());
  // A rerun with nothing changed does no work.
  const std::string again = std::string("make -q -f ") + PFC_SOURCE_DIR + "/pipelines/match.mk BIN=" + PFC_BIN_DIR +
                            " A=" + data + "horse0.off B=" + data + "horse14.off OUT=" + out +
                            " RENDER=0 SYM=" + data + "horse.sym.txt";
  CHECK(std::system(again.c_str()) == 0);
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
