#pragma once
// Naming, for every stage pfc-<x>: the one library entry point is
// `pfc::run_<x>(inputs, const <X>Params&)` (subcommands: `run_<x>_<sub>`),
// declared in the header named after the stage (matching/features.h for
// pfc-features), returning a `<X>Result` (PersistenceRun, that name being
// taken) or the output itself (a Mesh, a render Scene); the output's format
// lives in io/ (`write_<format>` beside `read_<format>`, and the params echo,
// io/params.h).
//
// The shape of every pfc-<stage> program: CLI11 parsing with one help
// template, input "-" = stdin and output "-" = stdout, one-line errors,
// exit codes 0 (success), 1 (data/runtime error), 2 (usage error).
//
//   int main(int argc, char** argv) {
//     pfc::Stage stage("critical", "Critical points of a vertex field", argc, argv);
//     std::string input = "-", output = "-";
//     stage.add_input(input, "curvature PLY (from pfc-curvature)");
//     stage.add_output(output);
//     pfc::MorseParams params;
//     stage.app().add_option("--field", params.field, "…")->capture_default_str();
//     return stage.run([&] {
//       ... read, call the library, write ...
//     });
//   }
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "io/envelope.h"
#include "core/error.h"

namespace pfc {

// A CLI11 check for a number strictly between 0 and 1 (e.g. tau).
CLI::Validator open_unit_interval();

class Stage {
 public:
  // `name` without the "pfc-" prefix.
  Stage(const std::string& name, const std::string& description, int argc, char** argv);

  CLI::App& app() { return app_; }
  const std::string& tool() const { return tool_; }  // "pfc-<name>"
  bool quiet() const { return quiet_; }
  bool verbose() const { return verbose_; }

  // The positional INPUT (default "-", stdin) and -o/--output (default "-", stdout).
  void add_input(std::string& input, const std::string& what);
  void add_output(std::string& output, const std::string& what = "output file");

  // Parses the command line (usage error: message on stderr, exit 2; --help:
  // exit 0), then runs `body`; pfc::Error and std::exception become
  // "pfc-<name>: error: <message>" on one line and exit 1.
  int run(const std::function<void()>& body);

  // The producer block for output files: tool, argv, and `params`.
  Producer producer(const json& params) const;

  // A log line on stderr (suppressed by -q); `verbose` lines need -v.
  void log(const std::string& line) const;
  void debug(const std::string& line) const;
  // A warning of a pfc file ({"severity", "message", ...}, io/matches.h) as
  // "warning: <message>": an untrusted one even under -q (-q silences
  // progress, not a result that may not be trusted), a note like log.
  void warn(const json& warning) const;

 private:
  std::string tool_;
  std::vector<std::string> argv_;
  CLI::App app_;
  int argc_;
  char** argv_raw_;
  bool quiet_ = false;
  bool verbose_ = false;
};

}  // namespace pfc
