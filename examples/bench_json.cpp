// pfc-bench-json: pfc's JSON text reader and writer (io/json_text.h) beside
// nlohmann's own parse() and dump(), on real intermediate files (prints
// figures; not a test).
//   pfc-bench-json [--reps N] FILE.json ...
//   pfc-bench-json --only pfc-read|nlohmann-read|pfc-write|nlohmann-write [--reps N] FILE.json
// For each file: whether both readers build the same value, whether the two
// compact writers give the same bytes (and the first number they write
// differently), then the median time of each over N runs (default 21),
// run in turn A B A B so that a drift of the machine's speed moves both,
// and the median of the pair-by-pair ratios. --only runs one of the four N
// times on the first file (for timing whole processes from outside).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/json_text.h"

namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "pfc-bench-json: error: cannot open '%s'\n", path.c_str());
    std::exit(1);
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

double time_once(const std::function<void()>& f) {
  const auto t0 = Clock::now();
  f();
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A and B run in turn `reps` times: medians of each (seconds) and of A/B.
struct AB {
  double a = 0, b = 0, ratio = 0;
};
AB paired(int reps, const std::function<void()>& a, const std::function<void()>& b) {
  std::vector<double> ta, tb, r;
  a();  // warm-up
  b();
  for (int i = 0; i < reps; ++i) {
    ta.push_back(time_once(a));
    tb.push_back(time_once(b));
    r.push_back(ta.back() / tb.back());
  }
  return {median(ta), median(tb), median(r)};
}

// Counts numbers (leaves) of `v`, by type.
void count_leaves(const json& v, long& floats, long& ints) {
  if (v.is_structured()) {
    for (const auto& x : v) count_leaves(x, floats, ints);
  } else if (v.is_number_float()) {
    ++floats;
  } else if (v.is_number()) {
    ++ints;
  }
}

// The first float whose text differs between the two writers, and how many do.
void compare_floats(const json& v, long& n_differ, std::string& first) {
  if (v.is_structured()) {
    for (const auto& x : v) compare_floats(x, n_differ, first);
    return;
  }
  if (!v.is_number_float()) return;
  std::string ours;
  pfc::append_json_compact(v, ours);
  const std::string theirs = v.dump();
  if (ours != theirs) {
    if (n_differ == 0) first = "pfc " + ours + " vs nlohmann " + theirs;
    ++n_differ;
  }
}

void report(const std::string& path, int reps) {
  const std::string text = slurp(path);
  const json ours = pfc::parse_json_text(text);
  const json theirs = json::parse(text);
  long floats = 0, ints = 0;
  count_leaves(ours, floats, ints);
  std::printf("%s: %.2f MB, %ld floats, %ld integers\n", path.c_str(), text.size() / 1e6, floats, ints);
  std::printf("  read:  same value from both readers: %s\n", ours == theirs && ours.dump() == theirs.dump() ? "yes" : "NO");

  std::string a, b;
  pfc::append_json_compact(ours, a);
  b = ours.dump();
  long n_differ = 0;
  std::string first;
  compare_floats(ours, n_differ, first);
  std::printf("  write: same bytes from both writers: %s", a == b ? "yes\n" : "NO");
  if (a != b)
    std::printf(" (%zu vs %zu bytes; %ld of %ld floats written differently, first: %s)\n", a.size(),
                b.size(), n_differ, floats, first.c_str());

  json sink;
  const AB r = paired(
      reps, [&] { sink = pfc::parse_json_text(text); }, [&] { sink = json::parse(text); });
  std::printf("  read:  pfc %.2f ms, nlohmann::json::parse %.2f ms; pfc/nlohmann %.3f (median of %d pairs)\n",
              1e3 * r.a, 1e3 * r.b, r.ratio, reps);
  std::string out;
  const AB w = paired(
      reps,
      [&] {
        std::string fresh;  // a new string each time, as write_document builds one
        pfc::append_json_compact(ours, fresh);
        out.swap(fresh);
      },
      [&] { out = ours.dump(); });
  std::printf("  write: pfc %.2f ms, nlohmann dump() %.2f ms; pfc/nlohmann %.3f (median of %d pairs)\n",
              1e3 * w.a, 1e3 * w.b, w.ratio, reps);
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 21;
  std::string only;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--reps" && i + 1 < argc) {
      reps = std::max(1, std::atoi(argv[++i]));
    } else if (arg == "--only" && i + 1 < argc) {
      only = argv[++i];
    } else {
      files.push_back(arg);
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "usage: pfc-bench-json [--only pfc-read|nlohmann-read|pfc-write|nlohmann-write]"
                         " [--reps N] FILE.json ...\n");
    return 2;
  }
  if (!only.empty()) {
    const std::string text = slurp(files[0]);
    const json doc = only.find("write") != std::string::npos ? pfc::parse_json_text(text) : json();
    size_t bytes = 0;
    for (int i = 0; i < reps; ++i) {
      if (only == "pfc-read") {
        bytes += pfc::parse_json_text(text).size();
      } else if (only == "nlohmann-read") {
        bytes += json::parse(text).size();
      } else if (only == "pfc-write") {
        std::string out;
        pfc::append_json_compact(doc, out);
        bytes += out.size();
      } else if (only == "nlohmann-write") {
        bytes += doc.dump().size();
      } else {
        std::fprintf(stderr, "pfc-bench-json: error: unknown --only '%s'\n", only.c_str());
        return 2;
      }
    }
    std::printf("%zu\n", bytes);
    return 0;
  }
  for (const auto& f : files) report(f, reps);
  return 0;
}
