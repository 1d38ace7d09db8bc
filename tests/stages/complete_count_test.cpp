// pfc-complete's extension on a real pair of two meshings: tosca_5k cat0
// against cat2 through pipelines/match.mk (docs/DESIGN.md, "The count").
#include <cstdlib>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "test_support.h"

TEST_CASE("pfc-complete: tosca_5k cat0 -> cat2 ends with at least 25 right correspondences", "[stages][complete][slow]") {
  const std::string data = pfc_test::data_path("tosca_5k/");
  if (!pfc_test::data_available({data + "cat0.off", data + "cat2.off", data + "cat2.truth.txt", data + "cat0.sym.txt"}))
    return;
  pfc_test::TempDir dir;
  const std::string cmd = std::string("make -s -f ") + PFC_SOURCE_DIR + "/pipelines/match.mk BIN=" + PFC_BIN_DIR +
                          " A=" + data + "cat0.off B=" + data + "cat2.off TRUTH=" + data + "cat2.truth.txt SYM=" +
                          data + "cat0.sym.txt OUT=" + dir.path + " DENSE=0 RENDER=0 -j2 >" + dir.path +
                          "/make.log 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::ifstream in(dir.path + "/evaluation.json");
  const nlohmann::json e = nlohmann::json::parse(in);
  INFO("correspondences " << e["n_correspondences"] << ", correct " << e["n_correct"] << ", C " << e["C"]);
  // Measured 35, all correct, C 0.0069; 15 (C 0.0080) without the extension (--no-extend).
  CHECK(e["n_correct"].get<int>() >= 25);
  CHECK(e["C"].get<double>() < 0.012);
}
