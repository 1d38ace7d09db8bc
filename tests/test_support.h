#pragma once
// What the command-line tests share: running a stage as a user does (fork,
// exec, timeout, captured stderr), temporary directories, file helpers.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

namespace pfc_test {

namespace fs = std::filesystem;

struct RunResult {
  int code = -1;         // exit status, -1 if none
  int signal = 0;        // terminating signal, 0 if none
  bool timed_out = false;
  std::string err;       // stderr
};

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

// Whether the test data file `path` (e.g. under ../shared/data) is there:
// without it a test is skipped with a warning, except under CI=true, where
// it fails.
inline bool data_available(const std::string& path) {
  if (std::ifstream(path).good()) return true;
  const char* ci = std::getenv("CI");
  if (ci && std::string(ci) == "true") FAIL("missing test data " << path);
  WARN("skipped: missing test data " << path);
  return false;
}

}  // namespace pfc_test
