// Reproducibility: the same input and parameters give the same bytes, across
// runs, directories and thread counts.
#include <catch2/catch.hpp>

#include "test_support.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

using json = nlohmann::json;

using namespace pfc_test;




// Every regular file under `dir`, relative path -> bytes.
std::map<std::string, std::string> tree(const std::string& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) m[fs::relative(e.path(), dir).string()] = slurp(e.path().string());
  return m;
}

void make_pair(const std::string& dir) {
  for (int pose : {0, 1})
    REQUIRE(run({bin("shape"), "creature", "--subdivisions", "3", "--pose", std::to_string(pose), "-o",
                 pose == 0 ? "a.off" : "b.off"}, dir).code == 0);
}

}  // namespace

TEST_CASE("repro: the match pipeline gives byte-identical files in two directories", "[repro][pipeline]") {
  TempDir one, two;
  const std::string mk = std::string(PFC_SOURCE_DIR) + "/pipelines/match.mk";
  for (const TempDir* d : {&one, &two}) {
    make_pair(d->path);
    const RunResult r = run({"/usr/bin/make", "-s", "-f", mk, "BIN=" + std::string(PFC_BIN_DIR), "A=a.off",
                             "B=b.off", "OUT=out", "EVALUATE=1", d == &one ? "-j1" : "-j2"}, d->path, 900);
    INFO("make stderr: " << r.err);
    REQUIRE(r.code == 0);
  }
  const auto a = tree(one.path + "/out"), b = tree(two.path + "/out");
  REQUIRE(a.size() >= 10);
  CHECK(a.size() == b.size());
  for (const auto& [name, bytes] : a) {
    INFO(name);
    REQUIRE(b.count(name) == 1);
    CHECK(bytes == b.at(name));
  }
}

TEST_CASE("repro: every stage gives the same bytes on a rerun and with other thread counts", "[repro]") {
  TempDir dir;
  make_pair(dir.path);
  const std::string d = dir.path;
  auto twice = [&](std::vector<std::string> argv, const std::string& out) {
    argv[0] = bin(argv[0]);
    argv.push_back("-o");
    argv.push_back(out);
    REQUIRE(run(argv, d).code == 0);
    const std::string first = slurp(d + "/" + out);
    REQUIRE(run(argv, d).code == 0);
    INFO(out);
    CHECK(slurp(d + "/" + out) == first);
    return first;
  };
  for (const std::string s : {"a", "b"}) {
    const std::string curv = twice({"curvature", "-q", s + ".off"}, s + ".curv.ply");
    for (const char* threads : {"1", "3"}) {  // PLY has no producer record: the bytes agree
      INFO("curvature --threads " << threads);
      CHECK(twice({"curvature", "-q", "--threads", threads, s + ".off"}, s + ".curv.ply") == curv);
    }
    twice({"critical", "-q", s + ".curv.ply"}, s + ".crit.json");
    twice({"persistence", "-q", s + ".crit.json"}, s + ".pers.json");
    twice({"sample", "-q", "--count", "100", s + ".off"}, s + ".samples.json");
    std::string ref;
    for (const char* threads : {"1", "2", "3", "0"}) {
      const std::string got = twice({"features", "-q", "--threads", threads, s + ".pers.json", "--mesh",
                                     s + ".off", "--samples", s + ".samples.json"}, s + ".desc.json");
      if (ref.empty()) ref = got;
      // producer.argv records --threads; everything else must agree.
      nlohmann::json x = nlohmann::json::parse(got), y = nlohmann::json::parse(ref);
      x.erase("producer");
      y.erase("producer");
      INFO("--threads " << threads);
      CHECK(x == y);
    }
    twice({"features", "-q", s + ".pers.json", "--mesh", s + ".off", "--samples", s + ".samples.json"},
          s + ".desc.json");
  }
  twice({"assign", "-q", "a.desc.json", "b.desc.json"}, "sigma1.json");
  twice({"kernel", "-q", "sigma1.json"}, "sigma2.json");
  twice({"complete", "-q", "sigma2.json"}, "sigma3.json");
  const std::string ev = twice({"evaluate", "-q", "sigma3.json", "--mesh-a", "a.off"}, "evaluation.json");
  for (const char* threads : {"1", "3"}) {
    nlohmann::json x = nlohmann::json::parse(
        twice({"evaluate", "-q", "--threads", threads, "sigma3.json", "--mesh-a", "a.off"}, "evaluation.json"));
    nlohmann::json y = nlohmann::json::parse(ev);
    x.erase("producer");
    y.erase("producer");
    INFO("evaluate --threads " << threads);
    CHECK(x == y);
  }
  twice({"degrade", "-q", "-t", "noise", "--seed", "7", "a.off"}, "noisy.off");
  twice({"shape", "torus", "--jitter", "0.1"}, "torus.off");
}
