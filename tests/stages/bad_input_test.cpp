// Bad input, stage by stage: every file of the corpus is refused with exit 1,
// ONE line "pfc-<stage>: error: ..." on stderr naming the file, no output file
// and no *.tmp left behind, no signal, no hang -- and the edge-* files, which
// are legitimately usable, are read: exit 0 and the counts each one must give.
//
// Mesh corpus: tests/corpus/mesh/ (committed; bad-* refused, edge-* read;
// see tests/corpus/make_corpus.py). JSON corpus: made here at run time by
// mutating the real outputs of a small pfc-shape pair (it needs fingerprints).
#include <catch2/catch.hpp>

#include "test_support.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/mesh_io.h"

namespace fs = std::filesystem;

namespace {

using json = nlohmann::json;

using namespace pfc_test;


// The refusal contract. `where` (if not empty) must appear in the message.
void check_refused(const RunResult& r, const std::string& stage, const std::string& out,
                   const std::string& dir, const std::string& where) {
  one_error_line(r, stage, where);
  CHECK_FALSE(fs::exists(dir + "/" + out));
  CHECK_FALSE(tmp_left(dir));
}

// Usable or cleanly refused.
void check_clean(const RunResult& r, const std::string& stage, const std::string& out,
                 const std::string& dir) {
  INFO("stderr: " << r.err);
  REQUIRE_FALSE(r.timed_out);
  REQUIRE(r.signal == 0);
  if (r.code == 0) {
    CHECK(r.err.find("error") == std::string::npos);
    if (out != "no-output") CHECK(fs::exists(dir + "/" + out));
    CHECK_FALSE(tmp_left(dir));
  } else {
    check_refused(r, stage, out, dir, "");
  }
}

std::vector<std::string> corpus(const std::string& prefix) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(std::string(PFC_SOURCE_DIR) + "/tests/corpus/mesh"))
    if (e.path().filename().string().rfind(prefix, 0) == 0) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

// How each mesh-reading stage is called on a mesh `m`, writing `out`.
std::vector<std::string> mesh_command(const std::string& stage, const std::string& m,
                                      const std::string& out) {
  if (stage == "curvature") return {bin(stage), "-q", m, "-o", out};
  if (stage == "sample") return {bin(stage), "-q", "--count", "8", m, "-o", out};
  if (stage == "degrade") return {bin(stage), "-q", "-t", "noise", m, "-o", out};
  if (stage == "info") return {bin(stage), "-q", m};
  if (stage == "features")  // the mesh is read first; the other inputs need not exist
    return {bin(stage), "-q", "missing.pers.json", "--mesh", m, "--samples", "missing.json", "-o", out};
  if (stage == "render") return {bin(stage), "-q", "points", m, "-o", out};
  if (stage == "remesh") return {bin(stage), "-q", "loop", m, "-o", out};
  if (stage == "smooth") return {bin(stage), "-q", "--min-noise", "0", m, "-o", out};
  return {};
}

// Every bad-* mesh through `stage`: refused (check_refused).
void mesh_corpus_case(const std::string& stage, const std::string& prefix) {
  const auto files = corpus(prefix);
  REQUIRE(files.size() >= 10);
  for (const auto& f : files) {
    TempDir dir;
    const std::string name = fs::path(f).filename().string();
    const std::string local = dir.path + "/" + name;
    fs::copy_file(f, local);
    const std::string out = stage == "info" ? "" : (stage == "degrade" || stage == "remesh" || stage == "smooth" ? "out.off" : stage == "render" ? "out.png" : "out.file");
    INFO("pfc-" << stage << " on " << name);
    const RunResult r = run(mesh_command(stage, name, out), dir.path, 60);
    check_refused(r, stage, out.empty() ? "no-output" : out, dir.path, name);
  }
}

// What reading each edge-* mesh must give. Every one is a usable surface, so
// every mesh-reading stage reads it (exit 0); counts after the reader's repairs.
struct EdgeCase {
  const char* file;
  int n_vertices, n_edges, n_faces;
  int n_flipped;     // faces re-oriented
  int n_dropped;     // degenerate or duplicate faces dropped
  int n_unused;      // vertices no face uses (kept)
  int n_components;  // of the face graph
};
const EdgeCase kEdgeCases[] = {
    {"edge-comments-and-quads.off", 8, 18, 12, 0, 0, 0, 1},    // a cube of 6 quads, each cut in 2
    {"edge-duplicate-faces.off", 4, 6, 4, 0, 2, 0, 1},         // a tetrahedron + 2 repeated faces
    {"edge-inconsistent-winding.off", 4, 6, 4, 1, 0, 0, 1},    // one face reversed
    {"edge-isolated-vertex.off", 5, 6, 4, 0, 0, 1, 1},         // a tetrahedron + a lone vertex
    {"edge-obj-relative-indices.obj", 4, 6, 4, 0, 0, 0, 1},    // negative OBJ indices
    {"edge-obj-texcoords-normals.obj", 4, 6, 4, 0, 0, 0, 1},   // f v/vt/vn
    {"edge-ply-ascii.ply", 4, 6, 4, 0, 0, 0, 1},
    {"edge-ply-binary.ply", 4, 6, 4, 0, 0, 0, 1},
    {"edge-ply-field.ply", 4, 6, 4, 0, 0, 0, 1},               // + a gauss_curv property
    {"edge-single-triangle.off", 3, 3, 1, 0, 0, 0, 1},
    {"edge-stl-ascii.stl", 4, 6, 4, 0, 0, 0, 1},               // triangle soup, vertices merged
    {"edge-stl-binary.stl", 4, 6, 4, 0, 0, 0, 1},
    {"edge-tetra-too-small-for-r.off", 4, 6, 4, 0, 0, 0, 1},
    {"edge-two-components.off", 8, 12, 8, 0, 0, 0, 2},         // two tetrahedra apart
    {"edge-zero-area-face.off", 4, 6, 3, 0, 0, 0, 1},          // a face on 3 collinear points, kept
};

// The entry of `name` (a file name), nullptr if it has none.
const EdgeCase* edge_case(const std::string& name) {
  for (const EdgeCase& c : kEdgeCases)
    if (name == c.file) return &c;
  return nullptr;
}

// The vertex and face counts of the mesh a stage wrote to `out`.
std::pair<int, int> output_counts(const std::string& stage, const std::string& out, const std::string& stdout_text) {
  if (stage == "info") {
    // "mesh: V vertices, E edges, F faces"
    int v = -1, e = -1, f = -1;
    std::sscanf(stdout_text.c_str(), "mesh: %d vertices, %d edges, %d faces", &v, &e, &f);
    return {v, f};
  }
  if (stage == "sample") {
    const json doc = json::parse(slurp(out));
    return {doc["mesh"]["n_vertices"].get<int>(), doc["mesh"]["n_faces"].get<int>()};
  }
  const pfc::Mesh m = pfc::read_mesh(out);
  return {static_cast<int>(m.n_vertices()), static_cast<int>(m.n_faces())};
}

// Every edge-* mesh through `stage`: exit 0, nothing on stderr, the output
// there (no *.tmp), and the counts the mesh must have (pfc-remesh loop:
// V + E vertices, 4F faces; the other stages keep the mesh's counts).
void edge_corpus_case(const std::string& stage) {
  const auto files = corpus("edge-");
  REQUIRE(files.size() == sizeof(kEdgeCases) / sizeof(kEdgeCases[0]));
  for (const auto& f : files) {
    TempDir dir;
    const std::string name = fs::path(f).filename().string();
    fs::copy_file(f, dir.path + "/" + name);
    const EdgeCase* expected = edge_case(name);
    REQUIRE(expected);  // a new edge-* file needs its line in kEdgeCases
    const EdgeCase& c = *expected;
    const std::string out = stage == "info" ? "" : stage == "curvature" ? "out.ply" : stage == "sample" ? "out.json" : "out.off";
    INFO("pfc-" << stage << " on " << name);
    const std::string stdout_path = dir.path + "/stdout";
    const RunResult r = run(mesh_command(stage, name, out), dir.path, 60, stdout_path);
    INFO("stderr: " << r.err);
    REQUIRE_FALSE(r.timed_out);
    REQUIRE(r.signal == 0);
    CHECK(r.code == 0);
    CHECK(r.err.empty());
    CHECK_FALSE(tmp_left(dir.path));
    if (r.code != 0) continue;  // the next file: each one is reported
    REQUIRE((out.empty() || fs::exists(dir.path + "/" + out)));
    const auto counts = output_counts(stage, dir.path + "/" + out, slurp(stdout_path));
    const bool loop = stage == "remesh";
    CHECK(counts.first == (loop ? c.n_vertices + c.n_edges : c.n_vertices));
    CHECK(counts.second == (loop ? 4 * c.n_faces : c.n_faces));
  }
}

}  // namespace

// ---- meshes ------------------------------------------------------------------

TEST_CASE("bad input: truncated, malformed, non-finite and non-manifold meshes are refused by pfc-curvature", "[bad_input]") {
  mesh_corpus_case("curvature", "bad-");
}
TEST_CASE("bad input: truncated, malformed, non-finite and non-manifold meshes are refused by pfc-sample", "[bad_input]") {
  mesh_corpus_case("sample", "bad-");
}
TEST_CASE("bad input: truncated, malformed, non-finite and non-manifold meshes are refused by pfc-degrade", "[bad_input]") {
  mesh_corpus_case("degrade", "bad-");
}
TEST_CASE("bad input: truncated, malformed, non-finite and non-manifold meshes are refused by pfc-info", "[bad_input]") {
  mesh_corpus_case("info", "bad-");
}
TEST_CASE("bad input: truncated, malformed, non-finite and non-manifold meshes are refused by pfc-features --mesh", "[bad_input]") {
  mesh_corpus_case("features", "bad-");
}
TEST_CASE("bad input: truncated, malformed, non-finite and non-manifold meshes are refused by pfc-remesh", "[bad_input]") {
  mesh_corpus_case("remesh", "bad-");
}
TEST_CASE("bad input: truncated, malformed, non-finite and non-manifold meshes are refused by pfc-smooth", "[bad_input]") {
  mesh_corpus_case("smooth", "bad-");
}
TEST_CASE("bad input: edge-case meshes (single triangle, duplicates, components, ...) are read by pfc-curvature", "[bad_input]") {
  edge_corpus_case("curvature");
}
TEST_CASE("bad input: edge-case meshes are read by pfc-sample", "[bad_input]") {
  edge_corpus_case("sample");
}
TEST_CASE("bad input: edge-case meshes are read by pfc-degrade", "[bad_input]") {
  edge_corpus_case("degrade");
}
TEST_CASE("bad input: edge-case meshes are read by pfc-info", "[bad_input]") {
  edge_corpus_case("info");
}
TEST_CASE("bad input: edge-case meshes are read by pfc-remesh", "[bad_input]") {
  edge_corpus_case("remesh");
}
TEST_CASE("bad input: edge-case meshes are read by pfc-smooth", "[bad_input]") {
  edge_corpus_case("smooth");
}
TEST_CASE("bad input: edge-case meshes are read with the expected repairs", "[bad_input]") {
  const auto files = corpus("edge-");
  REQUIRE(files.size() == sizeof(kEdgeCases) / sizeof(kEdgeCases[0]));
  for (const auto& f : files) {
    const std::string name = fs::path(f).filename().string();
    INFO(name);
    const EdgeCase* expected = edge_case(name);
    REQUIRE(expected);  // a new edge-* file needs its line in kEdgeCases
    const EdgeCase& c = *expected;
    pfc::MeshFile m;
    try {
      m = pfc::read_mesh_file(f);
    } catch (const pfc::Error& e) {
      FAIL_CHECK("refused: " << e.what());
      continue;
    }
    CHECK(static_cast<int>(m.mesh.n_vertices()) == c.n_vertices);
    CHECK(static_cast<int>(m.mesh.n_edges()) == c.n_edges);
    CHECK(static_cast<int>(m.mesh.n_faces()) == c.n_faces);
    CHECK(m.report.n_flipped_faces == c.n_flipped);
    CHECK(m.report.n_dropped_faces == c.n_dropped);
    CHECK(m.report.n_unused_vertices == c.n_unused);
    CHECK(m.report.n_components == c.n_components);
  }
}

TEST_CASE("bad input: a mesh too small for R samples gives fewer samples from pfc-sample", "[bad_input]") {
  TempDir dir;
  fs::copy_file(std::string(PFC_SOURCE_DIR) + "/tests/corpus/mesh/edge-tetra-too-small-for-r.off",
                dir.path + "/t.off");
  const RunResult r = run({bin("sample"), "--count", "800", "t.off", "-o", "s.json"}, dir.path);
  INFO("stderr: " << r.err);
  REQUIRE(r.signal == 0);
  REQUIRE(r.code == 0);
  // More samples asked for than there are vertices: each of the 4 once.
  const json doc = json::parse(slurp(dir.path + "/s.json"));
  CHECK(doc["samples"].size() == 4);
}

TEST_CASE("bad input: a mesh on stdin that is truncated is refused by pfc-curvature", "[bad_input]") {
  TempDir dir;
  fs::copy_file(std::string(PFC_SOURCE_DIR) + "/tests/corpus/mesh/bad-truncated-faces.off",
                dir.path + "/t.off");
  const RunResult r = run({"/bin/sh", "-c", bin("curvature") + " -q - -o out.ply < t.off"}, dir.path);
  check_refused(r, "curvature", "out.ply", dir.path, "stdin");
}

// ---- JSON intermediate files -------------------------------------------------

namespace {

// The real chain on a small creature pair, made once per test run.
struct Chain {
  std::string dir;
  bool ok = false;
};

const Chain& chain() {
  static Chain c = [] {
    Chain ch;
    static TempDir keep;
    ch.dir = keep.path;
    make_creature_sigma3(ch.dir);
    const RunResult r = run({bin("dense"), "-q", "sigma3.json", "--mesh-a", "a.off", "--mesh-b", "b.off", "--k-end",
                             "40", "-o", "map.json"},
                            ch.dir, 300);
    if (r.code != 0) FAIL("chain step failed: pfc-dense: " << r.err);
    ch.ok = true;
    return ch;
  }();
  return c;
}

// One consumer of a JSON file: the stage, the file it reads (the one mutated)
// and its command line with "@" standing for the mutated file.
struct Consumer {
  std::string stage;
  std::string file;
  std::vector<std::string> args;
  std::vector<std::string> essential;  // payload keys the reader needs (others are informative)
};

std::vector<Consumer> consumers() {
  return {
      {"persistence", "a.crit.json", {"-q", "@", "-o", "out.json"}, {"field", "components", "critical", "mesh"}},
      {"features", "a.pers.json", {"-q", "@", "--mesh", "a.off", "--samples", "a.samples.json", "-o", "out.json"},
       {"features", "mesh"}},
      {"features", "a.samples.json", {"-q", "a.pers.json", "--mesh", "a.off", "--samples", "@", "-o", "out.json"},
       {"samples", "mesh"}},
      {"assign", "a.desc.json", {"-q", "@", "b.desc.json", "-o", "out.json"},
       {"features", "scale", "geodesics", "vectors", "mesh"}},
      {"assign", "b.desc.json", {"-q", "a.desc.json", "@", "-o", "out.json"},
       {"features", "scale", "geodesics", "vectors", "mesh"}},
      {"kernel", "sigma1.json", {"-q", "@", "-o", "out.json"}, {"stage", "meshes", "sides", "pairs"}},
      {"complete", "sigma2.json", {"-q", "@", "-o", "out.json"}, {"stage", "meshes", "sides", "pairs"}},
      {"evaluate", "sigma3.json", {"-q", "@", "--mesh-a", "a.off", "-o", "out.json"},
       {"stage", "meshes", "sides", "pairs"}},
      {"pair", "sigma3.json", {"-q", "@", "--map", "map.json", "--mesh-a", "a.off", "--mesh-b", "b.off", "-o", "out.json"},
       {"stage", "meshes", "sides", "pairs"}},
      {"pair", "map.json", {"-q", "sigma3.json", "--map", "@", "--mesh-a", "a.off", "--mesh-b", "b.off", "-o", "out.json"},
       {"meshes", "orientation", "a_to_b", "b_to_a"}},
  };
}

// Copies the chain's files into `dir`, writes `bytes` as the consumer's
// input under `name`, runs it.
RunResult run_consumer(const Consumer& c, const std::string& dir, const std::string& name,
                       const std::string& bytes) {
  for (const auto& e : fs::directory_iterator(chain().dir))
    if (e.is_regular_file() && e.path().filename().string()[0] != '.')
      fs::copy_file(e.path(), dir + "/" + e.path().filename().string(),
                    fs::copy_options::overwrite_existing);
  spit(dir + "/" + name, bytes);
  std::vector<std::string> argv{bin(c.stage)};
  for (const auto& a : c.args) argv.push_back(a == "@" ? name : a);
  return run(argv, dir, 120);
}

// Mutations that make a file unusable: name -> bytes from the original document.
// Payload keys not in `essential` are mutated under the name "informative-...":
// a reader may ignore them.
std::vector<std::pair<std::string, std::string>> bad_variants(const std::string& original,
                                                              const std::string& other_format,
                                                              const std::vector<std::string>& essential) {
  json doc = json::parse(original);
  std::vector<std::pair<std::string, std::string>> v;
  v.push_back({"empty", ""});
  v.push_back({"whitespace", "  \n\n"});
  v.push_back({"truncated-half", original.substr(0, original.size() / 2)});
  v.push_back({"truncated-end", original.substr(0, original.size() - 3)});
  std::string malformed = original;
  malformed[malformed.find(':')] = ',';
  v.push_back({"malformed", malformed});
  v.push_back({"nan-literal", "{\"format\": NaN}"});
  v.push_back({"not-an-object", "[1, 2, 3]\n"});
  v.push_back({"a-string", "\"pfc\"\n"});
  v.push_back({"binary", std::string("ply\nformat binary_little_endian 1.0\n\x00\x01\xff\xfe", 40)});
  v.push_back({"deep-nesting", std::string(100000, '[') + std::string(100000, ']')});
  v.push_back({"wrong-format", other_format});
  json d = doc;
  d["format_version"] = "2.0";
  v.push_back({"version-2", d.dump()});
  d["format_version"] = "one";
  v.push_back({"version-garbage", d.dump()});
  d.erase("format_version");
  v.push_back({"version-missing", d.dump()});
  d = doc;
  d.erase("format");
  v.push_back({"format-missing", d.dump()});
  d = doc;
  d["format"] = 7;
  v.push_back({"format-number", d.dump()});
  std::string overflow = doc.dump();
  const size_t at = overflow.find("\"n_vertices\":");
  if (at != std::string::npos) {
    const size_t num = at + 13, end = overflow.find_first_of(",}", num);
    overflow.replace(num, end - num, "1e999");
    v.push_back({"number-overflow", overflow});
  }
  // Every payload key (not the envelope) replaced by a wrong type, then removed.
  for (const auto& kv : doc.items()) {
    const std::string k = kv.key();
    if (k == "format" || k == "format_version" || k == "producer") continue;
    const bool needed = std::find(essential.begin(), essential.end(), k) != essential.end();
    d = doc;
    d[k] = json::array({"wrong type"});
    v.push_back({(needed ? "" : "informative-") + std::string("wrong-type-") + k, d.dump()});
    d.erase(k);
    v.push_back({(needed ? "" : "informative-") + std::string("missing-") + k, d.dump()});
  }
  return v;
}

// Adds unknown keys at the top level and in every object one level down.
std::string with_unknown_keys(const std::string& original) {
  json doc = json::parse(original);
  for (auto& kv : doc.items())
    if (kv.value().is_object()) kv.value()["zz_unknown_inner"] = json{{"x", 1}};
  doc["zz_unknown"] = json{{"nested", {1, 2, 3}}, {"s", "text"}};
  return doc.dump(1);
}

}  // namespace

TEST_CASE("bad input: truncated, malformed and wrong-format JSON is refused by every JSON-reading stage", "[bad_input][json]") {
  REQUIRE(chain().ok);
  for (const Consumer& c : consumers()) {
    const std::string original = slurp(chain().dir + "/" + c.file);
    // A valid pfc document of another format.
    const std::string other =
        slurp(chain().dir + "/" + (c.file == "a.crit.json" ? "a.pers.json" : "a.crit.json"));
    for (const auto& [what, bytes] : bad_variants(original, other, c.essential)) {
      TempDir dir;
      const std::string name = "in-" + what + ".json";
      INFO("pfc-" << c.stage << " reading " << c.file << " as " << what);
      const RunResult r = run_consumer(c, dir.path, name, bytes);
      if (what.rfind("informative-", 0) == 0)
        check_clean(r, c.stage, "out.json", dir.path);
      else
        check_refused(r, c.stage, "out.json", dir.path, name);
    }
  }
}

TEST_CASE("bad input: JSON files with unknown extra keys are accepted by every JSON-reading stage", "[bad_input][json]") {
  REQUIRE(chain().ok);
  for (const Consumer& c : consumers()) {
    TempDir dir;
    INFO("pfc-" << c.stage << " reading " << c.file << " with unknown keys");
    const RunResult r = run_consumer(c, dir.path, "extra.json", with_unknown_keys(slurp(chain().dir + "/" + c.file)));
    INFO("stderr: " << r.err);
    REQUIRE(r.signal == 0);
    CHECK(r.code == 0);
    CHECK(fs::exists(dir.path + "/out.json"));
  }
}

TEST_CASE("bad input: an intermediate file made for another mesh is refused (fingerprint)", "[bad_input][json]") {
  REQUIRE(chain().ok);
  TempDir dir;
  const std::string d = chain().dir;
  SECTION("pfc-features: persistence of mesh b with mesh a") {
    const RunResult r = run({bin("features"), "-q", d + "/b.pers.json", "--mesh", d + "/a.off", "--samples",
                             d + "/a.samples.json", "-o", "out.json"}, dir.path);
    check_refused(r, "features", "out.json", dir.path, "b.pers.json");
  }
  SECTION("pfc-features: samples of mesh b with mesh a") {
    const RunResult r = run({bin("features"), "-q", d + "/a.pers.json", "--mesh", d + "/a.off", "--samples",
                             d + "/b.samples.json", "-o", "out.json"}, dir.path);
    check_refused(r, "features", "out.json", dir.path, "b.samples.json");
  }
  SECTION("pfc-persistence --mesh: critical cells of mesh a with mesh b") {
    const RunResult r = run({bin("persistence"), "-q", d + "/a.crit.json", "--mesh", d + "/b.curv.ply",
                             "-o", "out.json"}, dir.path);
    check_refused(r, "persistence", "out.json", dir.path, "a.crit.json");
  }
  SECTION("pfc-pair: mesh b given as mesh a") {
    const RunResult r = run({bin("pair"), "-q", d + "/sigma3.json", "--map", d + "/map.json", "--mesh-a", d + "/b.off",
                             "--mesh-b", d + "/b.off", "-o", "out.json"}, dir.path);
    check_refused(r, "pair", "out.json", dir.path, "sigma3.json");
  }
  SECTION("pfc-pair: a map of the meshes exchanged") {
    json map = json::parse(slurp(d + "/map.json"));
    std::swap(map["meshes"]["a"], map["meshes"]["b"]);
    std::swap(map["a_to_b"], map["b_to_a"]);
    spit(dir.path + "/swapped.json", map.dump());
    const RunResult r = run({bin("pair"), "-q", d + "/sigma3.json", "--map", "swapped.json", "--mesh-a", d + "/a.off",
                             "--mesh-b", d + "/b.off", "-o", "out.json"}, dir.path);
    check_refused(r, "pair", "out.json", dir.path, "swapped.json");
  }
  SECTION("pfc-evaluate --mesh-a: matches with mesh b as mesh a") {
    const RunResult r = run({bin("evaluate"), "-q", d + "/sigma3.json", "--mesh-a", d + "/b.off", "-o",
                             "out.json"}, dir.path);
    check_refused(r, "evaluate", "out.json", dir.path, "");
  }
}

TEST_CASE("bad input: vertex and feature indices out of range in JSON files are refused", "[bad_input][json]") {
  REQUIRE(chain().ok);
  struct Edit {
    std::string what;
    Consumer consumer;
    std::function<void(json&)> edit;
  };
  const auto cs = consumers();
  const std::vector<Edit> edits = {
      {"sample vertex 10^9", cs[2], [](json& d) { d["samples"][0] = 1000000000; }},
      {"negative sample vertex", cs[2], [](json& d) { d["samples"][0] = -5; }},
      {"no samples", cs[2], [](json& d) { d["samples"] = json::array(); }},
      {"feature vertex 10^9", cs[1], [](json& d) { d["features"][0]["vertex"] = 1000000000; }},
      {"feature vertex not an integer", cs[1], [](json& d) { d["features"][0]["vertex"] = 1.5; }},
      {"critical vertex 10^9", cs[0], [](json& d) { d["critical"][0]["vertex"] = 1000000000; }},
      {"saddle down index out of range", cs[0], [](json& d) {
         for (auto& c : d["critical"])
           if (c["dim"] == 1) { c["down"][0] = 1000000; break; }
       }},
      {"field shorter than the mesh", cs[0], [](json& d) { d["field"]["values"].erase(0); }},
      {"descriptor feature vertex 10^9", cs[3], [](json& d) { d["features"][0]["vertex"] = 1000000000; }},
      {"descriptor vectors of different lengths", cs[3], [](json& d) { d["vectors"][0].erase(0); }},
      {"descriptor geodesics not square", cs[3], [](json& d) { d["geodesics"].erase(0); }},
      {"descriptor scale zero", cs[3], [](json& d) { d["scale"] = 0; }},
      {"pair index 999", cs[5], [](json& d) { d["pairs"][0]["a"] = 999; }},
      {"pair index negative", cs[5], [](json& d) { d["pairs"][0]["b"] = -1; }},
      {"feature in two pairs", cs[5], [](json& d) { d["pairs"][1]["a"] = d["pairs"][0]["a"]; }},
      {"wrong matches stage", cs[5], [](json& d) { d["stage"] = "sigma2"; }},
      {"side geodesics wrong size", cs[6], [](json& d) { d["sides"]["a"]["geodesics"].erase(0); }},
      {"pair feature index 999", cs[8], [](json& d) { d["pairs"][0]["b"] = 999; }},
      {"map face id 10^9", cs[9], [](json& d) { d["a_to_b"]["face"][0] = 1000000000; }},
      {"map shorter than the mesh", cs[9], [](json& d) { d["b_to_a"]["vertex"].erase(0); }},
  };
  for (const Edit& e : edits) {
    TempDir dir;
    json doc = json::parse(slurp(chain().dir + "/" + e.consumer.file));
    e.edit(doc);
    INFO("pfc-" << e.consumer.stage << ": " << e.what);
    const RunResult r = run_consumer(e.consumer, dir.path, "edited.json", doc.dump(1));
    check_refused(r, e.consumer.stage, "out.json", dir.path, "");
  }
}

TEST_CASE("bad input: pfc-info refuses bad JSON with one line and accepts unknown keys", "[bad_input][json]") {
  REQUIRE(chain().ok);
  TempDir dir;
  const std::string original = slurp(chain().dir + "/a.pers.json");
  spit(dir.path + "/trunc.json", original.substr(0, original.size() / 2));
  check_refused(run({bin("info"), "trunc.json"}, dir.path), "info", "no-output", dir.path, "trunc.json");
  spit(dir.path + "/extra.json", with_unknown_keys(original));
  const RunResult r = run({bin("info"), "extra.json"}, dir.path);
  CHECK(r.signal == 0);
  CHECK(r.code == 0);
}

TEST_CASE("bad input: pfc-assign refuses a bad dissimilarity and records the one it used", "[bad_input]") {
  REQUIRE(chain().ok);
  TempDir dir;
  for (const std::string f : {"a.desc.json", "b.desc.json"})
    fs::copy_file(chain().dir + "/" + f, dir.path + "/" + f);
  for (const std::vector<std::string>& flags : std::vector<std::vector<std::string>>{
           {"--dissimilarity", "euclid"}, {"--area-radius", "0"}, {"--area-steps", "0"}}) {
    std::vector<std::string> argv{bin("assign"), "-q"};
    argv.insert(argv.end(), flags.begin(), flags.end());
    for (const std::string a : {"a.desc.json", "b.desc.json", "-o", "out.json"}) argv.push_back(a);
    const RunResult r = run(argv, dir.path);
    INFO(flags[0] << " " << flags[1] << ": " << r.err);
    CHECK(r.signal == 0);
    CHECK(r.code != 0);
    CHECK(lines_of(r.err).size() == 1);
    CHECK_FALSE(fs::exists(dir.path + "/out.json"));
    CHECK_FALSE(tmp_left(dir.path));
  }
  for (const std::string d : {"area", "vectors"}) {
    const RunResult r = run({bin("assign"), "-q", "--dissimilarity", d, "a.desc.json", "b.desc.json", "-o",
                             d + ".json"},
                            dir.path);
    REQUIRE(r.code == 0);
    const json m = json::parse(slurp(dir.path + "/" + d + ".json"));
    CHECK(m["history"]["assign"]["dissimilarity"] == d);
    CHECK(m["pairs"].size() > 0);
  }
}
