// Reproducibility: the same input and parameters give the same bytes, across
// runs, directories and thread counts.
#include <catch2/catch.hpp>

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

struct RunResult {
  int code = -1;         // exit status, -1 if none
  int signal = 0;        // terminating signal, 0 if none
  bool timed_out = false;
  std::string err;       // stderr
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

[[maybe_unused]] void spit(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

std::string bin(const std::string& stage) { return std::string(PFC_BIN_DIR) + "/pfc-" + stage; }

// Runs argv (argv[0] a path) in `cwd` with stdin from /dev/null, stdout to
// `out_path` (or /dev/null), killing it after `timeout` seconds.
RunResult run(const std::vector<std::string>& argv, const std::string& cwd,
              double timeout = 120, const std::string& out_path = "/dev/null") {
  const std::string err_path = cwd + "/.stderr." + std::to_string(::getpid());
  pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    int in = ::open("/dev/null", O_RDONLY);
    int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  RunResult r;
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  for (;;) {
    pid_t w = ::waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > timeout) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (WIFEXITED(status)) r.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.err = slurp(err_path);
  ::unlink(err_path.c_str());
  return r;
}

[[maybe_unused]] std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

[[maybe_unused]] bool tmp_left(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.size() > 4 && n.compare(n.size() - 4, 4, ".tmp") == 0) return true;
  }
  return false;
}

// A fresh directory under /tmp, removed at the end.
struct TempDir {
  std::string path;
  TempDir() {
    char tmpl[] = "/tmp/pfc-repro-XXXXXX";
    path = ::mkdtemp(tmpl);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};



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
    twice({"curvature", "-q", s + ".off"}, s + ".curv.ply");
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
  twice({"evaluate", "-q", "sigma3.json", "--mesh-a", "a.off"}, "evaluation.json");
  twice({"degrade", "-q", "-t", "noise", "--seed", "7", "a.off"}, "noisy.off");
  twice({"shape", "torus", "--jitter", "0.1"}, "torus.off");
}
