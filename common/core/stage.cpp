#include "core/stage.h"

#include <cstdlib>
#include <malloc.h>
#include <exception>
#include <iostream>

namespace pfc {

CLI::Validator open_unit_interval() {
  return CLI::Validator(
      [](std::string& v) {
        char* end = nullptr;
        const double t = std::strtod(v.c_str(), &end);
        if (end == v.c_str() || *end != 0) return std::string("not a number: " + v);
        return (t > 0 && t < 1) ? std::string() : std::string("must lie in (0, 1)");
      },
      "(0, 1)");
}

Stage::Stage(const std::string& name, const std::string& description, int argc, char** argv)
    : tool_("pfc-" + name), app_(description, "pfc-" + name), argc_(argc), argv_raw_(argv) {
  // argv[0] recorded as the tool name, so outputs do not depend on the install path.
  argv_.push_back(tool_);
  for (int i = 1; i < argc; ++i) argv_.emplace_back(argv[i]);
  app_.set_version_flag("--version", std::string("pfc ") + PFC_VERSION);
  app_.add_flag("-q,--quiet", quiet_, "Print nothing but errors on stderr");
  app_.add_flag("-v,--verbose", verbose_, "Print details on stderr");
  app_.get_formatter()->column_width(34);
  // A stage is a short process that builds and drops large arrays: keep freed
  // memory for reuse instead of returning it to the kernel and faulting it in
  // again (a fifth of a stage's time went to page faults on TOSCA meshes).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);
}

void Stage::add_input(std::string& input, const std::string& what) {
  app_.add_option("input", input, what + "; '-' = stdin")->capture_default_str()->type_name("FILE");
}

void Stage::add_output(std::string& output, const std::string& what) {
  app_.add_option("-o,--output", output, what + "; '-' = stdout (written atomically)")
      ->capture_default_str()
      ->type_name("FILE");
}

int Stage::run(const std::function<void()>& body) {
  try {
    app_.parse(argc_, argv_raw_);
  } catch (const CLI::CallForHelp& e) {
    std::cout << app_.help();
    return 0;
  } catch (const CLI::CallForAllHelp& e) {
    std::cout << app_.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::CallForVersion& e) {
    std::cout << e.what() << "\n";
    return 0;
  } catch (const CLI::ParseError& e) {
    std::cerr << tool_ << ": usage error: " << e.what() << " (see " << tool_ << " --help)\n";
    return 2;
  }
  try {
    body();
  } catch (const std::bad_alloc&) {
    std::cerr << tool_ << ": error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::string msg = e.what();
    for (char& c : msg)
      if (c == '\n' || c == '\r') c = ' ';
    std::cerr << tool_ << ": error: " << msg << "\n";
    return 1;
  }
  return 0;
}

Producer Stage::producer(const json& params) const {
  Producer p;
  p.tool = tool_;
  p.argv = argv_;
  p.params = params;
  return p;
}

void Stage::log(const std::string& line) const {
  if (!quiet_) std::cerr << tool_ << ": " << line << "\n";
}

void Stage::warn(const json& warning) const {
  const std::string line = "warning: " + warning.value("message", std::string());
  if (warning.value("severity", std::string()) == "untrusted")
    std::cerr << tool_ << ": " << line << "\n";
  else
    log(line);
}

void Stage::debug(const std::string& line) const {
  if (verbose_ && !quiet_) std::cerr << tool_ << ": " << line << "\n";
}

}  // namespace pfc
