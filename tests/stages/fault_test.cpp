// Faults: a stage killed mid-run leaves no output a later stage would accept,
// a full disk or an unusable output directory gives a one-line error, and the
// Makefile pipeline stops at the first failed stage and resumes from there.
#include <catch2/catch.hpp>

#include "test_support.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/mount.h>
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



// Starts argv in cwd (stdio to /dev/null) and returns its pid.
pid_t spawn(const std::vector<std::string>& argv, const std::string& cwd) {
  pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    int devnull = ::open("/dev/null", O_RDWR);
    ::dup2(devnull, 0);
    ::dup2(devnull, 1);
    ::dup2(devnull, 2);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  return pid;
}

std::string data_mesh(const std::string& name) {
  return data_path("tosca/" + name);
}


std::map<std::string, fs::file_time_type> mtimes(const std::string& dir) {
  std::map<std::string, fs::file_time_type> m;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) m[e.path().filename().string()] = e.last_write_time();
  return m;
}

}  // namespace

TEST_CASE("faults: a stage killed by SIGTERM or SIGKILL leaves no output file", "[fault][slow]") {
  TempDir dir;
  std::string mesh = data_mesh("cat0.off");
  if (!fs::exists(mesh)) {
    REQUIRE(run({bin("shape"), "icosphere", "--subdivisions", "7", "-o", "big.off"}, dir.path).code == 0);
    mesh = "big.off";
  }
  // pfc-sample with 800 geodesic farthest points on cat0 takes seconds: kill it
  // at several moments, with both signals.
  for (int sig : {SIGTERM, SIGKILL}) {
    for (int ms : {50, 300, 1000, 2500}) {
      INFO("signal " << sig << " after " << ms << " ms");
      const pid_t pid = spawn({bin("sample"), "-q", "--count", "800", mesh, "-o", "s.json"}, dir.path);
      std::this_thread::sleep_for(std::chrono::milliseconds(ms));
      ::kill(pid, sig);
      int status = 0;
      ::waitpid(pid, &status, 0);
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
        // Finished before the signal: the output is whole.
        CHECK(fs::exists(dir.path + "/s.json"));
        fs::remove(dir.path + "/s.json");
        continue;
      }
      CHECK(WIFSIGNALED(status));
      CHECK_FALSE(fs::exists(dir.path + "/s.json"));
      if (sig == SIGTERM) CHECK_FALSE(tmp_left(dir.path));  // the handler removes OUT.<pid>.tmp
      // A SIGKILL may leave OUT.<pid>.tmp: no stage reads it as s.json.
      for (const auto& e : fs::directory_iterator(dir.path))
        if (e.path().extension() == ".tmp") fs::remove(e.path());
    }
  }
}

TEST_CASE("faults: a full disk gives one error line and no output", "[fault]") {
  TempDir dir;
  REQUIRE(run({bin("shape"), "icosphere", "--subdivisions", "5", "-o", "s.off"}, dir.path).code == 0);
  SECTION("stdout is /dev/full") {
    const RunResult r = run({bin("curvature"), "-q", "s.off"}, dir.path, 120, "/dev/full");
    one_error_line(r, "curvature", "stdout");
  }
  SECTION("a 64 KiB tmpfs as the output directory") {
    const std::string mnt = dir.path + "/full";
    fs::create_directory(mnt);
    if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=64k") != 0) {
      WARN("cannot mount a tmpfs here (not root?): skipped");
      return;
    }
    const RunResult r = run({bin("curvature"), "-q", "s.off", "-o", "full/s.curv.ply"}, dir.path);
    one_error_line(r, "curvature", "No space left on device");
    CHECK_FALSE(fs::exists(mnt + "/s.curv.ply"));
    CHECK_FALSE(tmp_left(mnt));
    ::umount(mnt.c_str());
  }
}

TEST_CASE("faults: an unusable output directory gives one error line", "[fault]") {
  TempDir dir;
  REQUIRE(run({bin("shape"), "icosphere", "--subdivisions", "2", "-o", "s.off"}, dir.path).code == 0);
  spit(dir.path + "/afile", "x");
  SECTION("missing directory") {
    one_error_line(run({bin("sample"), "-q", "--count", "5", "s.off", "-o", "no/such/dir/s.json"}, dir.path),
                   "sample", "no/such/dir/s.json");
  }
  SECTION("a file where the directory should be") {
    one_error_line(run({bin("sample"), "-q", "--count", "5", "s.off", "-o", "afile/s.json"}, dir.path),
                   "sample", "afile/s.json");
  }
  SECTION("the output is a directory") {
    fs::create_directory(dir.path + "/adir");
    one_error_line(run({bin("sample"), "-q", "--count", "5", "s.off", "-o", "adir"}, dir.path), "sample",
                   "adir");
    CHECK_FALSE(tmp_left(dir.path));
  }
  if (::geteuid() != 0) {
    SECTION("a read-only directory") {
      fs::create_directory(dir.path + "/ro");
      ::chmod((dir.path + "/ro").c_str(), 0555);
      one_error_line(run({bin("sample"), "-q", "--count", "5", "s.off", "-o", "ro/s.json"}, dir.path),
                     "sample", "Permission denied");
    }
  }
}

TEST_CASE("faults: the match pipeline stops at a failed stage and a rerun resumes from it", "[fault][pipeline]") {
  TempDir dir;
  REQUIRE(run({bin("shape"), "creature", "--subdivisions", "2", "--pose", "0", "-o", "a.off"}, dir.path).code == 0);
  REQUIRE(run({bin("shape"), "creature", "--subdivisions", "2", "--pose", "1", "-o", "b.off"}, dir.path).code == 0);
  const std::string mk = std::string(PFC_SOURCE_DIR) + "/pipelines/match.mk";
  const std::vector<std::string> base{"/usr/bin/make", "-s", "-f", mk, "BIN=" + std::string(PFC_BIN_DIR),
                                      "A=a.off", "B=b.off", "OUT=out", "SAMPLES=40"};
  std::vector<std::string> failing = base;
  failing.push_back("PFC_KERNEL=false");
  const RunResult r1 = run(failing, dir.path, 600);
  INFO("make stderr: " << r1.err);
  REQUIRE(r1.signal == 0);
  CHECK(r1.code != 0);
  const std::string out = dir.path + "/out";
  for (const char* f : {"a.curv.ply", "a.crit.json", "a.pers.json", "a.samples.json", "a.desc.json",
                        "b.desc.json", "sigma1.json"})
    CHECK(fs::exists(out + "/" + f));
  CHECK_FALSE(fs::exists(out + "/sigma2.json"));
  CHECK_FALSE(fs::exists(out + "/correspondences.json"));
  const auto before = mtimes(out);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // coarse file-system clocks
  const RunResult r2 = run(base, dir.path, 600);
  INFO("rerun stderr: " << r2.err);
  REQUIRE(r2.code == 0);
  CHECK(fs::exists(out + "/sigma2.json"));
  CHECK(fs::exists(out + "/correspondences.json"));
  const auto after = mtimes(out);
  for (const auto& [name, t] : before) {
    INFO(name << " was redone");
    CHECK(after.at(name) == t);
  }
}
