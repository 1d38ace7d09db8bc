// Tests of common/io/mesh_io.h: every format round-trips positions and faces,
// "-" reads stdin with the format sniffed, PLY (binary and ASCII) carries
// per-vertex fields, malformed input is refused with one line naming the
// file, inconsistent winding is re-oriented, and a failed write leaves no file.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "core/mesh.h"
#include "io/mesh_io.h"
#include "synthetic/shape.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using pfc::Mesh;
using pfc_test::error_of;
using pfc_test::slurp;
using pfc_test::spit;
using pfc_test::TempDir;
using pfc_test::tmp_left;

using Face = std::array<int, 3>;

// The faces as 0-based vertex-id triples, in face order.
std::vector<Face> faces_of(const Mesh& m) {
  std::vector<Face> out;
  for (auto f : m.faces()) {
    Face t{};
    int k = 0;
    for (auto v : m.fv_range(f)) t[k++] = v.idx();
    out.push_back(t);
  }
  return out;
}

// A face up to rotation (same winding): its smallest vertex first.
Face rotated(Face t) {
  while (t[0] != std::min({t[0], t[1], t[2]})) t = {t[1], t[2], t[0]};
  return t;
}

std::vector<Face> rotated_faces(const Mesh& m) {
  std::vector<Face> out = faces_of(m);
  for (Face& t : out) t = rotated(t);
  return out;
}

// The mesh's triangles as coordinates rounded to float32, each rotated to
// start at its smallest corner, sorted: what survives a triangle soup (STL).
std::vector<std::array<float, 9>> soup(const Mesh& m) {
  std::vector<std::array<float, 9>> out;
  for (auto f : m.faces()) {
    std::array<std::array<float, 3>, 3> c{};
    int k = 0;
    for (auto v : m.fv_range(f)) {
      const auto& p = m.point(v);
      c[k++] = {static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])};
    }
    const int first = static_cast<int>(std::min_element(c.begin(), c.end()) - c.begin());
    std::array<float, 9> t{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) t[3 * i + j] = c[(first + i) % 3][j];
    out.push_back(t);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// A tetrahedron, consistently wound (outward normals).
const char* kTetraOff =
    "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

// The message of the pfc::Error that `f` throws ("" if none).

// Six times the signed volume enclosed by a closed mesh.
double signed_volume6(const Mesh& m) {
  double v = 0;
  for (auto f : m.faces()) {
    std::array<OpenMesh::Vec3d, 3> p;
    int k = 0;
    for (auto vh : m.fv_range(f)) p[k++] = m.point(vh);
    v += OpenMesh::dot(p[0], OpenMesh::cross(p[1], p[2]));
  }
  return v;
}

}  // namespace

TEST_CASE("mesh_io: every format round-trips positions and faces", "[mesh_io]") {
  TempDir dir;
  const Mesh m = pfc::make_icosphere(1.3, 2);  // positions not representable in float32
  for (const std::string ext : {"off", "obj", "ply", "stl"}) {
    INFO("format " << ext);
    const std::string path = dir.path + "/m." + ext;
    pfc::write_mesh(path, m);
    CHECK(pfc::written_mesh_format(path) == ext);
    const pfc::MeshFile back = pfc::read_mesh_file(path);
    REQUIRE(back.mesh.n_vertices() == m.n_vertices());
    REQUIRE(back.mesh.n_faces() == m.n_faces());
    CHECK(back.report.n_flipped_faces == 0);
    CHECK(back.report.n_dropped_faces == 0);
    if (ext == "stl") {  // a triangle soup: vertex ids are not kept, the triangles are
      CHECK(soup(back.mesh) == soup(m));
      continue;
    }
    CHECK(rotated_faces(back.mesh) == rotated_faces(m));
    double worst = 0;
    for (auto v : m.vertices()) {
      const auto& p = m.point(v);
      const auto& q = back.mesh.point(v);
      for (int k = 0; k < 3; ++k) {
        if (ext == "off") CHECK(q[k] == p[k]);  // written in the shortest exact form
        if (ext == "ply") CHECK(q[k] == static_cast<double>(static_cast<float>(p[k])));  // float32
        worst = std::max(worst, std::abs(q[k] - p[k]));
      }
    }
    CHECK(worst < 1e-6);
  }
}

TEST_CASE("mesh_io: the written format follows the extension", "[mesh_io]") {
  CHECK(pfc::written_mesh_format("a.OFF") == "off");
  CHECK(pfc::written_mesh_format("a.Ply") == "ply");
  CHECK(pfc::written_mesh_format("-") == "off");
  CHECK(pfc::written_mesh_format("dir.d/noext") == "off");
  const std::string msg = error_of([] { pfc::written_mesh_format("a.xyz"); });
  CHECK(msg.find("a.xyz") != std::string::npos);
  CHECK(msg.find("unknown mesh format") != std::string::npos);
}

TEST_CASE("mesh_io: '-' reads stdin, the format sniffed from the content", "[mesh_io]") {
  TempDir dir;
  const Mesh m = pfc::make_icosphere(1.0, 1);
  for (const std::string ext : {"off", "obj", "ply", "stl"}) {
    INFO("format " << ext);
    const std::string path = dir.path + "/m." + ext;
    pfc::write_mesh(path, m);
    const std::string bytes = slurp(path);
    CHECK(pfc::mesh_format(bytes, "-") == ext);
    CHECK(pfc::mesh_format(bytes, dir.path + "/no-extension") == ext);
    const pfc::MeshFile parsed = pfc::parse_mesh(bytes, "-");
    CHECK(parsed.mesh.n_vertices() == m.n_vertices());
    CHECK(parsed.mesh.n_faces() == m.n_faces());
    pfc::MeshFile from_stdin;
    {
      pfc_test::StdinFrom in(bytes);
      from_stdin = pfc::read_mesh_file("-");
    }
    CHECK(from_stdin.mesh.n_vertices() == m.n_vertices());
    CHECK(from_stdin.mesh.n_faces() == m.n_faces());
    if (ext != "stl") CHECK(faces_of(from_stdin.mesh) == faces_of(parsed.mesh));
  }
  // ASCII STL is sniffed by its "solid" line.
  const std::string ascii_stl =
      "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n"
      "  endloop\n endfacet\nendsolid t\n";
  CHECK(pfc::mesh_format(ascii_stl, "-") == "stl");
  CHECK(pfc::parse_mesh(ascii_stl, "-").mesh.n_faces() == 1);
  // The extension wins over the content.
  CHECK(pfc::mesh_format(kTetraOff, "x.ply") == "ply");
  // A mesh on stdin that is broken is named "stdin" in the message.
  const std::string msg = error_of([] { pfc::parse_mesh("OFF\n4 4 0\n0 0 0\n", "-"); });
  CHECK(msg.find("stdin") != std::string::npos);
}

TEST_CASE("mesh_io: PLY, binary and ASCII, carries per-vertex fields and quality", "[mesh_io]") {
  TempDir dir;
  const Mesh m = pfc::make_icosphere(1.0, 2);
  std::vector<double> k1(m.n_vertices()), k2(m.n_vertices());
  for (size_t i = 0; i < k1.size(); ++i) {
    k1[i] = 0.1 * static_cast<double>(i) - 7.3;
    k2[i] = 1.0 / (1.0 + static_cast<double>(i));
  }
  for (const bool ascii : {false, true}) {
    INFO((ascii ? "ascii" : "binary"));
    const std::string path = dir.path + (ascii ? "/a.ply" : "/b.ply");
    pfc::write_mesh_ply(path, m, {{"k1", k1}, {"k2", k2}}, "k2", ascii);
    const std::string bytes = slurp(path);
    CHECK(bytes.find(ascii ? "format ascii" : "format binary_little_endian") != std::string::npos);
    CHECK(bytes.find("property float k1") != std::string::npos);
    CHECK(bytes.find("property float quality") != std::string::npos);
    const pfc::MeshFile back = pfc::read_mesh_file(path);
    CHECK(faces_of(back.mesh) == faces_of(m));
    REQUIRE(back.fields.count("k1") == 1);
    REQUIRE(back.fields.count("k2") == 1);
    REQUIRE(back.fields.count("quality") == 1);
    const auto& f1 = pfc::require_field(back, "k1", path);
    const auto& f2 = pfc::require_field(back, "k2", path);
    const auto& q = pfc::require_field(back, "quality", path);
    REQUIRE(f1.size() == m.n_vertices());
    int off = 0;
    for (size_t i = 0; i < f1.size(); ++i) {
      // Stored as float32; ASCII text of a float reads back to the same float.
      off += f1[i] != static_cast<double>(static_cast<float>(k1[i]));
      off += f2[i] != static_cast<double>(static_cast<float>(k2[i]));
      off += q[i] != f2[i];
    }
    CHECK(off == 0);
    const std::string msg = error_of([&] { pfc::require_field(back, "gauss_curv", path); });
    CHECK(msg.find("gauss_curv") != std::string::npos);
    CHECK(msg.find(path) != std::string::npos);
    CHECK(msg.find("k1") != std::string::npos);  // lists the fields there are
  }
  // Other formats have no fields.
  pfc::write_mesh(dir.path + "/m.off", m);
  CHECK(pfc::read_mesh_file(dir.path + "/m.off").fields.empty());
  // A field with a wrong size or a non-finite value is not written.
  std::vector<double> bad = k1;
  bad[5] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(pfc::write_mesh_ply(dir.path + "/nan.ply", m, {{"k1", bad}}, "", false), pfc::Error);
  bad.pop_back();
  CHECK_THROWS_AS(pfc::write_mesh_ply(dir.path + "/short.ply", m, {{"k1", bad}}, "", false), pfc::Error);
  CHECK_FALSE(fs::exists(dir.path + "/nan.ply"));
  CHECK_FALSE(fs::exists(dir.path + "/short.ply"));
}

TEST_CASE("mesh_io: malformed input is refused with one line naming the file", "[mesh_io]") {
  struct Case {
    const char* name;
    std::string bytes;
    const char* says;  // a word the message must contain
  };
  const std::vector<Case> cases = {
      {"empty.off", "", "empty"},
      {"blank.off", "  \n\t\n", "empty"},
      {"short.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n", "truncated"},
      {"few-faces.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n", "truncated"},
      {"nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", "finite"},
      {"index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "7"},
      {"nofaces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "faces"},
      {"degenerate.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n", "faces"},
      {"fin.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n", "non-manifold"},
      {"moebius.off",
       "OFF\n5 5 0\n1 0 0\n0.3 0.95 0.2\n-0.8 0.6 -0.2\n-0.8 -0.6 0.2\n0.3 -0.95 -0.2\n"
       "3 0 1 2\n3 1 2 3\n3 2 3 4\n3 3 4 0\n3 4 0 1\n",
       "orientable"},
      {"garbage.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n", "end_header"},
      {"bad.stl", std::string(84, '\0') + "xx", "truncated"},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const std::string msg = error_of([&] { pfc::parse_mesh(c.bytes, c.name); });
    INFO("message: " << msg);
    REQUIRE_FALSE(msg.empty());
    CHECK(msg.find(c.name) != std::string::npos);
    CHECK(msg.find(c.says) != std::string::npos);
    CHECK(msg.find('\n') == std::string::npos);
  }
  // A file that is not there.
  TempDir dir;
  const std::string msg = error_of([&] { pfc::read_mesh_file(dir.path + "/missing.off"); });
  CHECK(msg.find("missing.off") != std::string::npos);
  CHECK(msg.find("No such file") != std::string::npos);
}

TEST_CASE("mesh_io: inconsistent winding is re-oriented, vertex ids kept", "[mesh_io]") {
  // kTetraOff with its second face reversed.
  const std::string flipped =
      "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 3 1 0\n3 0 3 2\n3 1 2 3\n";
  const pfc::MeshFile good = pfc::parse_mesh(kTetraOff, "good.off");
  const pfc::MeshFile mended = pfc::parse_mesh(flipped, "flipped.off");
  CHECK(good.report.n_flipped_faces == 0);
  CHECK(mended.report.n_flipped_faces == 1);
  CHECK(mended.report.orientable);
  CHECK(mended.report.n_components == 1);
  REQUIRE(mended.mesh.n_faces() == 4);
  // Every edge has its two faces on opposite sides: each directed edge once.
  std::set<std::pair<int, int>> directed;
  for (const Face& t : faces_of(mended.mesh))
    for (int k = 0; k < 3; ++k) directed.insert({t[k], t[(k + 1) % 3]});
  CHECK(directed.size() == 12);
  for (const auto& e : directed) CHECK(directed.count({e.second, e.first}) == 1);
  // The majority's winding is kept (outward), so the volume is that of the good one.
  CHECK(signed_volume6(mended.mesh) == Approx(signed_volume6(good.mesh)));
  CHECK(std::abs(signed_volume6(good.mesh)) == Approx(1.0));
  CHECK(rotated_faces(mended.mesh) == rotated_faces(good.mesh));
  // Positions untouched.
  for (auto v : good.mesh.vertices()) CHECK(mended.mesh.point(v) == good.mesh.point(v));
}

TEST_CASE("mesh_io: a failed write leaves no file, and an old file whole", "[mesh_io]") {
  TempDir dir;
  const Mesh m = pfc::make_icosphere(1.0, 1);
  // Into a directory that does not exist.
  const std::string missing = dir.path + "/no/such/dir/m.off";
  const std::string msg = error_of([&] { pfc::write_mesh(missing, m); });
  CHECK(msg.find(missing) != std::string::npos);
  CHECK_FALSE(fs::exists(missing));
  // An unknown extension writes nothing.
  CHECK_THROWS_AS(pfc::write_mesh(dir.path + "/m.xyz", m), pfc::Error);
  CHECK_FALSE(fs::exists(dir.path + "/m.xyz"));
  // A refused write over an existing file keeps the old file as it was.
  const std::string out = dir.path + "/out.ply";
  spit(out, "old bytes");
  std::vector<double> nan(m.n_vertices(), 0.0);
  nan[3] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(pfc::write_mesh_ply(out, m, {{"f", nan}}, "f", true), pfc::Error);
  CHECK(slurp(out) == "old bytes");
  CHECK_FALSE(tmp_left(dir.path));
  // A successful one replaces it, and leaves no temporary file.
  pfc::write_mesh(out, m);
  CHECK(pfc::read_mesh(out).n_vertices() == m.n_vertices());
  CHECK_FALSE(tmp_left(dir.path));
  // "-" writes to stdout.
  std::string text;
  {
    pfc_test::StdoutTo capture;
    pfc::write_mesh("-", m);
    text = capture.text();
  }
  CHECK(text.rfind("OFF\n", 0) == 0);
  CHECK(pfc::parse_mesh(text, "-").mesh.n_faces() == m.n_faces());
}
