// pfc-complete's extension on a real pair of two meshings: tosca_5k cat0
// against cat2 through pipelines/match.mk (docs/DESIGN.md, "The count").
#include <cstdlib>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace {

// tosca_5k A -> B through match.mk (no dense map, no pictures); its evaluation.json.
nlohmann::json match_5k(const std::string& a, const std::string& b) {
  const std::string data = pfc_test::data_path("tosca_5k/");
  if (!pfc_test::data_available({data + a + ".off", data + b + ".off", data + b + ".truth.txt", data + a + ".sym.txt"}))
    return nullptr;
  pfc_test::TempDir dir;
  const std::string cmd = std::string("make -s -f ") + PFC_SOURCE_DIR + "/pipelines/match.mk BIN=" + PFC_BIN_DIR +
                          " A=" + data + a + ".off B=" + data + b + ".off TRUTH=" + data + b + ".truth.txt SYM=" +
                          data + a + ".sym.txt OUT=" + dir.path + " DENSE=0 RENDER=0 -j2 >" + dir.path +
                          "/make.log 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::ifstream in(dir.path + "/evaluation.json");
  return nlohmann::json::parse(in);
}

}  // namespace

TEST_CASE("pfc-complete: the extension adds right correspondences to tosca_5k cat0 -> cat2", "[stages][complete][slow]") {
  const nlohmann::json e = match_5k("cat0", "cat2");
  if (e.is_null()) return;
  INFO("correspondences " << e["n_correspondences"] << ", correct " << e["n_correct"] << ", C " << e["C"]);
  // Measured 21, all correct, C 0.0061; 15 (C 0.0080) without the extension (--no-extend).
  CHECK(e["n_correct"].get<int>() >= 20);
  CHECK(e["C"].get<double>() < 0.0080);
}

TEST_CASE("pfc-complete: the extension's confirmation keeps tosca_5k centaur0 -> centaur5 precise", "[stages][complete][slow]") {
  const nlohmann::json e = match_5k("centaur0", "centaur5");
  if (e.is_null()) return;
  INFO("correspondences " << e["n_correspondences"] << ", correct " << e["n_correct"] << ", C " << e["C"]);
  // Measured 31, all correct, C 0.0074; 29, C 0.0067 without the extension;
  // 53 with 9 mismatches, C 0.0236 without the confirmation (--no-extend-confirm).
  CHECK(e["n_correct"].get<int>() > 29);
  CHECK(e["n_symmetric"].get<int>() + e["n_mismatch"].get<int>() <= 1);
  CHECK(e["C"].get<double>() < 0.0090);
}
