// Tests of common/core/stage.h, the shape of every pfc-<stage> program, on a
// stage built here and run in a child process (its own stdin, stdout, stderr
// and exit code): exit codes 0/1/2, help and version on stdout, one-line
// errors on stderr, "-" as stdin/stdout, the producer block, and output files
// that appear whole or not at all.
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "core/stage.h"
#include "io/atomic_file.h"
#include "io/envelope.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using pfc::json;
using pfc_test::slurp;
using pfc_test::spit;
using pfc_test::TempDir;
using pfc_test::tmp_left;

struct Outcome {
  int code = -1;    // exit status, -1 if the child did not exit
  std::string out;  // stdout
  std::string err;  // stderr
};

// What the demo stage's body does.
enum class Body { Copy, Fail, FailMultiline, Throw, Nan, Log };

// "pfc-demo [--tau T] [--count N] [INPUT|-] [-o OUTPUT|-]": copies INPUT to
// OUTPUT upper-cased (Copy), or fails in one of several ways.
int demo_main(const std::vector<std::string>& args, Body what) {
  std::vector<std::string> argv_text = {"/some/install/path/pfc-demo"};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(&a[0]);
  argv.push_back(nullptr);
  pfc::Stage stage("demo", "A demo stage", static_cast<int>(argv_text.size()), argv.data());
  std::string input = "-", output = "-";
  double tau = 0.75;
  int count = 8;
  stage.add_input(input, "text file");
  stage.add_output(output);
  stage.app().add_option("--tau", tau, "a tolerance")->check(pfc::open_unit_interval())->capture_default_str();
  stage.app().add_option("--count", count, "how many")->check(CLI::Range(1, 100))->capture_default_str();
  return stage.run([&] {
    switch (what) {
      case Body::Copy: {
        std::string text = pfc::read_file(input);
        for (char& c : text) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        json doc = pfc::make_envelope("pfc.demo", 1, stage.producer(json{{"tau", tau}, {"count", count}}), nullptr);
        doc["text"] = text;
        pfc::write_document(output, doc);
        break;
      }
      case Body::Fail: throw pfc::Error("cannot open 'x.ply': No such file or directory");
      case Body::FailMultiline: throw pfc::Error("first line\nsecond line\r\nthird");
      case Body::Throw: throw std::runtime_error("a runtime error");
      case Body::Nan: {
        json doc = pfc::make_envelope("pfc.demo", 1, stage.producer(json::object()), nullptr);
        doc["value"] = std::numeric_limits<double>::quiet_NaN();
        pfc::write_document(output, doc);
        break;
      }
      case Body::Log:
        stage.log("a log line");
        stage.debug("a debug line");
        break;
    }
  });
}

// Runs demo_main in a child process in `cwd` with `stdin_bytes` on stdin.
Outcome run_demo(const std::vector<std::string>& args, Body what, const std::string& cwd,
                 const std::string& stdin_bytes = "") {
  const std::string in = cwd + "/.stdin", out = cwd + "/.stdout", err = cwd + "/.stderr";
  spit(in, stdin_bytes);
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!std::freopen(in.c_str(), "rb", stdin) || !std::freopen(out.c_str(), "wb", stdout) ||
        !std::freopen(err.c_str(), "wb", stderr) || ::chdir(cwd.c_str()) != 0)
      ::_exit(126);
    const int code = demo_main(args, what);
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    ::_exit(code);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  Outcome o;
  if (WIFEXITED(status)) o.code = WEXITSTATUS(status);
  o.out = slurp(out);
  o.err = slurp(err);
  fs::remove(in);
  fs::remove(out);
  fs::remove(err);
  return o;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("stage: success is exit 0, with the output file written", "[stage]") {
  TempDir dir;
  spit(dir.path + "/in.txt", "hello");
  const Outcome o = run_demo({"-q", "in.txt", "-o", "out.json"}, Body::Copy, dir.path);
  INFO("stderr: " << o.err);
  CHECK(o.code == 0);
  CHECK(o.out.empty());  // the output went to the file, nothing to stdout
  CHECK(o.err.empty());
  const json doc = json::parse(slurp(dir.path + "/out.json"));
  CHECK(doc["text"] == "HELLO");
  // The producer block: the tool's name (not the install path) and the parameters.
  CHECK(doc["producer"]["tool"] == "pfc-demo");
  CHECK(doc["producer"]["argv"] == json({"pfc-demo", "-q", "in.txt", "-o", "out.json"}));
  CHECK(doc["producer"]["params"] == json({{"tau", 0.75}, {"count", 8}}));
  CHECK_FALSE(tmp_left(dir.path));
}

TEST_CASE("stage: '-' and no arguments mean stdin and stdout", "[stage]") {
  TempDir dir;
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"-q"}, std::vector<std::string>{"-q", "-", "-o", "-"}}) {
    INFO("arguments: " << args.size());
    const Outcome o = run_demo(args, Body::Copy, dir.path, "from stdin");
    INFO("stderr: " << o.err);
    CHECK(o.code == 0);
    const json doc = json::parse(o.out);
    CHECK(doc["text"] == "FROM STDIN");
    CHECK(doc["format"] == "pfc.demo");
  }
  // stdin to a file, a file to stdout.
  spit(dir.path + "/in.txt", "abc");
  CHECK(run_demo({"-q", "-o", "o.json"}, Body::Copy, dir.path, "xyz").code == 0);
  CHECK(json::parse(slurp(dir.path + "/o.json"))["text"] == "XYZ");
  const Outcome o = run_demo({"-q", "in.txt"}, Body::Copy, dir.path);
  CHECK(json::parse(o.out)["text"] == "ABC");
}

TEST_CASE("stage: --help and --version print to stdout and exit 0", "[stage]") {
  TempDir dir;
  const Outcome help = run_demo({"--help"}, Body::Fail, dir.path);
  CHECK(help.code == 0);
  CHECK(help.err.empty());
  CHECK(contains(help.out, "A demo stage"));
  CHECK(contains(help.out, "--tau"));
  CHECK(contains(help.out, "0.75"));  // the default is shown
  CHECK(contains(help.out, "-o,--output"));
  CHECK(contains(help.out, "'-' = stdin"));
  CHECK(contains(help.out, "-q,--quiet"));
  CHECK_FALSE(fs::exists(dir.path + "/x.ply"));
  CHECK(run_demo({"-h"}, Body::Fail, dir.path).out == help.out);
  const Outcome version = run_demo({"--version"}, Body::Fail, dir.path);
  CHECK(version.code == 0);
  CHECK(version.err.empty());
  CHECK(version.out.rfind("pfc ", 0) == 0);
  CHECK(pfc_test::lines_of(version.out).size() == 1);
}

TEST_CASE("stage: a usage error is exit 2 with one line on stderr, and the body does not run", "[stage]") {
  TempDir dir;
  const std::vector<std::vector<std::string>> bad = {
      {"--no-such-flag"}, {"--tau", "1.5"}, {"--tau", "abc"}, {"--count", "0"}, {"--count"}, {"a", "b"}};
  for (const auto& args : bad) {
    INFO("arguments: " << args[0] << (args.size() > 1 ? " " + args[1] : ""));
    const Outcome o = run_demo(args, Body::Copy, dir.path, "stdin text");
    INFO("stderr: " << o.err);
    CHECK(o.code == 2);
    CHECK(o.out.empty());
    const auto lines = pfc_test::lines_of(o.err);
    REQUIRE(lines.size() == 1);
    CHECK(lines[0].rfind("pfc-demo: usage error: ", 0) == 0);
    CHECK(contains(lines[0], "--help"));
  }
  CHECK(run_demo({"-q", "--tau", "0.5", "--count", "100"}, Body::Copy, dir.path, "ok").code == 0);
}

TEST_CASE("stage: a data error is exit 1 with one line 'pfc-<stage>: error: ...'", "[stage]") {
  TempDir dir;
  struct Case {
    Body body;
    const char* line;
  };
  const Case cases[] = {
      {Body::Fail, "pfc-demo: error: cannot open 'x.ply': No such file or directory"},
      {Body::FailMultiline, "pfc-demo: error: first line second line  third"},
      {Body::Throw, "pfc-demo: error: a runtime error"},
  };
  for (const Case& c : cases) {
    const Outcome o = run_demo({}, c.body, dir.path);
    INFO("stderr: " << o.err);
    CHECK(o.code == 1);
    CHECK(o.out.empty());
    CHECK(o.err == std::string(c.line) + "\n");
  }
  // A missing input file: the message names it.
  const Outcome o = run_demo({"missing.txt", "-o", "out.json"}, Body::Copy, dir.path);
  CHECK(o.code == 1);
  CHECK(pfc_test::lines_of(o.err).size() == 1);
  CHECK(contains(o.err, "pfc-demo: error: "));
  CHECK(contains(o.err, "missing.txt"));
  CHECK_FALSE(fs::exists(dir.path + "/out.json"));
}

TEST_CASE("stage: output appears whole or not at all", "[stage]") {
  TempDir dir;
  spit(dir.path + "/in.txt", "new");
  // A body that fails while writing leaves an old output as it was, and no temporary file.
  spit(dir.path + "/out.json", "old");
  Outcome o = run_demo({"-o", "out.json"}, Body::Nan, dir.path);
  CHECK(o.code == 1);
  CHECK(pfc_test::lines_of(o.err).size() == 1);
  CHECK(slurp(dir.path + "/out.json") == "old");
  CHECK_FALSE(tmp_left(dir.path));
  // ... and creates none when there was none.
  o = run_demo({"-o", "fresh.json"}, Body::Nan, dir.path);
  CHECK(o.code == 1);
  CHECK_FALSE(fs::exists(dir.path + "/fresh.json"));
  // Writing into a directory that does not exist: one line naming the output.
  o = run_demo({"-q", "in.txt", "-o", "no/such/out.json"}, Body::Copy, dir.path);
  CHECK(o.code == 1);
  CHECK(pfc_test::lines_of(o.err).size() == 1);
  CHECK(contains(o.err, "no/such/out.json"));
  // A successful run replaces the old file with the whole new one.
  o = run_demo({"-q", "in.txt", "-o", "out.json"}, Body::Copy, dir.path);
  CHECK(o.code == 0);
  CHECK(json::parse(slurp(dir.path + "/out.json"))["text"] == "NEW");
  CHECK_FALSE(tmp_left(dir.path));
}

TEST_CASE("stage: logs go to stderr, -q silences them, -v adds details", "[stage]") {
  TempDir dir;
  Outcome o = run_demo({}, Body::Log, dir.path);
  CHECK(o.code == 0);
  CHECK(o.out.empty());
  CHECK(o.err == "pfc-demo: a log line\n");
  o = run_demo({"-v"}, Body::Log, dir.path);
  CHECK(o.err == "pfc-demo: a log line\npfc-demo: a debug line\n");
  o = run_demo({"-q"}, Body::Log, dir.path);
  CHECK(o.err.empty());
  o = run_demo({"-q", "-v"}, Body::Log, dir.path);
  CHECK(o.err.empty());
}
