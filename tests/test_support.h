#pragma once
// What the command-line tests share: running a stage as a user does (fork,
// exec, timeout, captured stderr), temporary directories, file helpers, and
// the one rule for missing test data (data_available).
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <initializer_list>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

#include "core/error.h"

namespace pfc_test {

namespace fs = std::filesystem;

struct RunResult {
  int code = -1;         // exit status, -1 if none
  int signal = 0;        // terminating signal, 0 if none
  bool timed_out = false;
  std::string err;       // stderr
};

// The message of the pfc::Error that f() throws, or "" when it throws none.
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const pfc::Error& e) {
    return e.what();
  }
  return "";
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

inline void spit(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

inline std::string bin(const std::string& stage) { return std::string(PFC_BIN_DIR) + "/pfc-" + stage; }

// Runs argv (argv[0] a path) in `cwd` with stdin from /dev/null, stdout to
// `out_path` (or /dev/null), killing it after `timeout` seconds.
inline RunResult run(const std::vector<std::string>& argv, const std::string& cwd,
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

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

inline bool tmp_left(const std::string& dir) {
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
    std::string tmpl = "/tmp/pfc-test-XXXXXX";
    path = ::mkdtemp(&tmpl[0]);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// ---- stdin and stdout of the test process -----------------------------------
// For library calls that read "-" or write "-": file descriptors 0 and 1 are
// pointed at a temporary file for the guard's lifetime (so both std::cin /
// std::cout and C stdio see it), and restored after.

// stdin reads `bytes` while the guard lives.
class StdinFrom {
 public:
  explicit StdinFrom(const std::string& bytes) {
    std::string tmpl = "/tmp/pfc-stdin-XXXXXX";
    const int fd = ::mkstemp(&tmpl[0]);
    ::unlink(tmpl.c_str());
    for (size_t done = 0; done < bytes.size();) {
      const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
      if (n <= 0) break;
      done += static_cast<size_t>(n);
    }
    ::lseek(fd, 0, SEEK_SET);
    saved_ = ::dup(0);
    ::dup2(fd, 0);
    ::close(fd);
    std::clearerr(stdin);
    std::cin.clear();
  }
  ~StdinFrom() {
    ::dup2(saved_, 0);
    ::close(saved_);
    std::clearerr(stdin);
    std::cin.clear();
  }
  StdinFrom(const StdinFrom&) = delete;
  StdinFrom& operator=(const StdinFrom&) = delete;

 private:
  int saved_ = -1;
};

// What is written to stdout while the guard lives; text() reads it so far.
class StdoutTo {
 public:
  StdoutTo() {
    flush();
    std::string tmpl = "/tmp/pfc-stdout-XXXXXX";
    fd_ = ::mkstemp(&tmpl[0]);
    ::unlink(tmpl.c_str());
    saved_ = ::dup(1);
    ::dup2(fd_, 1);
  }
  ~StdoutTo() {
    flush();
    ::dup2(saved_, 1);
    ::close(saved_);
    ::close(fd_);
    std::cout.clear();
  }
  std::string text() const {
    flush();
    std::string out;
    char buf[4096];
    for (off_t at = 0;;) {
      const ssize_t n = ::pread(fd_, buf, sizeof buf, at);
      if (n <= 0) break;
      out.append(buf, static_cast<size_t>(n));
      at += n;
    }
    return out;
  }
  StdoutTo(const StdoutTo&) = delete;
  StdoutTo& operator=(const StdoutTo&) = delete;

 private:
  static void flush() {
    std::cout.flush();
    std::fflush(stdout);
  }
  int fd_ = -1, saved_ = -1;
};

// ---- test data -------------------------------------------------------------
// The meshes of ../shared/data (beside the source tree) are not part of the
// project. A test that needs them asks data_available() and returns when it
// says no: locally the test is skipped with a warning, but under CI=true the
// data must be there and its absence fails the test.

// `relative` under the shared data directory, e.g. data_path("tosca/cat0.off").
inline std::string data_path(const std::string& relative) { return std::string(PFC_DATA_DIR) + "/" + relative; }

// Whether missing data fails the test (CI=true) instead of skipping it.
inline bool data_required() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

// Reports that the test data `what` is missing: FAIL under CI=true, else WARN.
inline void report_missing_data(const std::string& what) {
  if (data_required()) FAIL("missing test data (CI=true): " << what);
  WARN("skipped: missing test data " << what);
}

// Whether every file of `paths` is there; if not, reports the first missing
// one (report_missing_data) and returns false.
inline bool data_available(std::initializer_list<std::string> paths) {
  for (const std::string& path : paths)
    if (!std::ifstream(path).good()) {
      report_missing_data(path);
      return false;
    }
  return true;
}
inline bool data_available(const std::string& path) { return data_available({path}); }

// ---- stages' results --------------------------------------------------------

// A stage's refusal: exit code 1, no signal, one stderr line
// "pfc-<stage>: error: ..." containing `what` (when not empty).
inline void one_error_line(const RunResult& r, const std::string& stage, const std::string& what) {
  INFO("stderr: " << r.err);
  REQUIRE_FALSE(r.timed_out);
  REQUIRE(r.signal == 0);
  CHECK(r.code == 1);
  const auto lines = lines_of(r.err);
  REQUIRE(lines.size() == 1);
  CHECK(lines[0].rfind("pfc-" + stage + ": error: ", 0) == 0);
  if (!what.empty()) CHECK(lines[0].find(what) != std::string::npos);
}

// The stages from two generated creature poses (same vertex ids: the truth
// is the identity) to Σ3, in `dir`: a.off, b.off, their per-mesh files
// (<s>.curv.ply ... <s>.desc.json, 40 samples), sigma1.json, sigma2.json and
// sigma3.json. FAILs at the first stage that fails.
inline void make_creature_sigma3(const std::string& dir) {
  auto step = [&](std::vector<std::string> argv) {
    argv[0] = bin(argv[0]);
    const RunResult r = run(argv, dir, 300);
    if (r.code != 0) FAIL("step failed: " << argv[0] << ": " << r.err);
  };
  step({"shape", "creature", "--subdivisions", "2", "--pose", "0", "-o", "a.off"});
  step({"shape", "creature", "--subdivisions", "2", "--pose", "1", "-o", "b.off"});
  for (const std::string s : {"a", "b"}) {
    step({"curvature", "-q", s + ".off", "-o", s + ".curv.ply"});
    step({"critical", "-q", s + ".curv.ply", "-o", s + ".crit.json"});
    step({"persistence", "-q", s + ".crit.json", "-o", s + ".pers.json"});
    step({"sample", "-q", "--count", "40", s + ".off", "-o", s + ".samples.json"});
    step({"features", "-q", s + ".pers.json", "--mesh", s + ".off", "--samples", s + ".samples.json", "-o",
          s + ".desc.json"});
  }
  step({"assign", "-q", "a.desc.json", "b.desc.json", "-o", "sigma1.json"});
  step({"kernel", "-q", "sigma1.json", "-o", "sigma2.json"});
  step({"complete", "-q", "sigma2.json", "-o", "sigma3.json"});
}

}  // namespace pfc_test
