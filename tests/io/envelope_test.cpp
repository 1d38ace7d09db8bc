// Tests of common/io/envelope.h: the envelope every pfc JSON file carries
// (format, version, producer, mesh), the checks on reading (format, major
// version, unknown keys ignored, the mesh fingerprint), and that no NaN or
// infinity is ever written.
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "io/envelope.h"
#include "synthetic/shape.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using pfc::json;
using pfc_test::error_of;
using pfc_test::slurp;
using pfc_test::spit;
using pfc_test::TempDir;
using pfc_test::tmp_left;


pfc::Producer producer() {
  pfc::Producer p;
  p.tool = "pfc-test";
  p.argv = {"pfc-test", "-q", "in.off"};
  p.params = json{{"tau", 0.75}, {"count", 8}};
  return p;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("envelope: a new document has format, version, producer and mesh", "[envelope]") {
  const pfc::Mesh mesh = pfc::make_icosphere(1.0, 1);
  const pfc::MeshInfo info = pfc::mesh_info(mesh);
  const json doc = pfc::make_envelope("pfc.test", 3, producer(), &info);
  CHECK(doc["format"] == "pfc.test");
  CHECK(doc["format_version"] == "3.0");
  CHECK(doc["producer"]["tool"] == "pfc-test");
  CHECK(doc["producer"]["argv"] == json({"pfc-test", "-q", "in.off"}));
  CHECK(doc["producer"]["params"]["tau"] == 0.75);
  CHECK(doc["producer"]["version"].is_string());
  CHECK(doc["mesh"]["n_vertices"] == 42);
  CHECK(doc["mesh"]["n_faces"] == 80);
  CHECK(doc["mesh"]["fingerprint"] == info.fingerprint);
  CHECK_FALSE(pfc::make_envelope("pfc.test", 1, producer(), nullptr).contains("mesh"));
}

TEST_CASE("envelope: the fingerprint is of counts, float32 positions and faces", "[envelope]") {
  const pfc::Mesh mesh = pfc::make_icosphere(1.0, 2);
  const pfc::MeshInfo info = pfc::mesh_info(mesh);
  CHECK(info.n_vertices == static_cast<int>(mesh.n_vertices()));
  CHECK(info.n_faces == static_cast<int>(mesh.n_faces()));
  REQUIRE(info.fingerprint.size() == 16);
  CHECK(info.fingerprint.find_first_not_of("0123456789abcdef") == std::string::npos);
  CHECK(pfc::mesh_info(pfc::make_icosphere(1.0, 2)).fingerprint == info.fingerprint);
  // A move below float32 precision is the same mesh (PLY files store float32) ...
  pfc::Mesh tiny = mesh;
  auto p = tiny.point(tiny.vertex_handle(7));
  p[0] = std::nextafter(p[0], 2.0);  // the next double: the same float32
  tiny.set_point(tiny.vertex_handle(7), p);
  CHECK(pfc::mesh_info(tiny).fingerprint == info.fingerprint);
  // ... a visible one is another mesh.
  pfc::Mesh moved = mesh;
  p = moved.point(moved.vertex_handle(7));
  p[0] += 1e-4;
  moved.set_point(moved.vertex_handle(7), p);
  CHECK(pfc::mesh_info(moved).fingerprint != info.fingerprint);
  // Other faces on the same vertices: another mesh (a square cut along either diagonal).
  pfc::Mesh d1, d2;
  for (pfc::Mesh* m : {&d1, &d2})
    for (const auto& q : {OpenMesh::Vec3d(0, 0, 0), OpenMesh::Vec3d(1, 0, 0), OpenMesh::Vec3d(1, 1, 0),
                          OpenMesh::Vec3d(0, 1, 0)})
      m->add_vertex(q);
  auto vh = [](int i) { return pfc::Mesh::VertexHandle(i); };
  d1.add_face(vh(0), vh(1), vh(2));
  d1.add_face(vh(0), vh(2), vh(3));
  d2.add_face(vh(0), vh(1), vh(3));
  d2.add_face(vh(1), vh(2), vh(3));
  CHECK(pfc::mesh_info(d1).fingerprint != pfc::mesh_info(d2).fingerprint);
  CHECK(pfc::mesh_info(pfc::make_icosphere(1.0, 1)).fingerprint != info.fingerprint);
  const pfc::Mesh scaled = pfc::make_icosphere(2.0, 2);
  CHECK(pfc::mesh_info(scaled).fingerprint != info.fingerprint);
  CHECK(pfc::to_json(info) == json{{"n_vertices", info.n_vertices},
                                   {"n_faces", info.n_faces},
                                   {"fingerprint", info.fingerprint}});
}

TEST_CASE("envelope: a written document reads back; unknown keys are ignored", "[envelope]") {
  TempDir dir;
  const pfc::MeshInfo info = pfc::mesh_info(pfc::make_icosphere(1.0, 1));
  json doc = pfc::make_envelope("pfc.test", 1, producer(), &info);
  doc["values"] = {0.1, 1e-300, -2.5, 3.0};
  doc["name"] = "caf\xc3\xa9 \"quoted\"";
  const std::string path = dir.path + "/t.json";
  pfc::write_document(path, doc);
  CHECK_FALSE(tmp_left(dir.path));
  const json back = pfc::read_document(path, "pfc.test", 1);
  CHECK(back == doc);
  // Unknown keys at any level, and a newer minor version, are accepted.
  json extra = doc;
  extra["format_version"] = "1.7";
  extra["future_key"] = {{"anything", json::array({1, 2})}};
  extra["mesh"]["future_field"] = true;
  pfc::write_document(path, extra);
  const json read = pfc::read_document(path, "pfc.test", 1);
  CHECK(read["values"] == doc["values"]);
  CHECK_NOTHROW(pfc::check_mesh(read, info, path));
  // From stdin.
  pfc_test::StdinFrom in(slurp(path));
  CHECK(pfc::read_document("-", "pfc.test", 1)["name"] == doc["name"]);
}

TEST_CASE("envelope: another format, another major version or no envelope is refused", "[envelope]") {
  TempDir dir;
  const std::string path = dir.path + "/t.json";
  const json doc = pfc::make_envelope("pfc.samples", 1, producer(), nullptr);
  pfc::write_document(path, doc);
  std::string msg = error_of([&] { pfc::read_document(path, "pfc.features", 1); });
  CHECK(contains(msg, path));
  CHECK(contains(msg, "pfc.samples"));
  CHECK(contains(msg, "pfc.features"));
  msg = error_of([&] { pfc::read_document(path, "pfc.samples", 2); });
  CHECK(contains(msg, path));
  CHECK(contains(msg, "version"));
  pfc::write_document(path, pfc::make_envelope("pfc.samples", 2, producer(), nullptr));
  CHECK_THROWS_AS(pfc::read_document(path, "pfc.samples", 1), pfc::Error);
  CHECK_NOTHROW(pfc::read_document(path, "pfc.samples", 2));
  struct Case {
    const char* bytes;
    const char* says;
  };
  const Case cases[] = {
      {"", "empty"},
      {"  \n", "empty"},
      {"{\"format\": \"pfc.samples\", ", "JSON"},
      {"[1, 2]", "format"},
      {"{\"format_version\": \"1.0\"}", "format"},
      {"{\"format\": \"pfc.samples\"}", "format_version"},
      {"{\"format\": \"pfc.samples\", \"format_version\": \"one\"}", "format_version"},
  };
  for (const Case& c : cases) {
    INFO("file: " << c.bytes);
    spit(path, c.bytes);
    msg = error_of([&] { pfc::read_document(path, "pfc.samples", 1); });
    INFO("message: " << msg);
    CHECK(contains(msg, path));
    CHECK(contains(msg, c.says));
    CHECK_FALSE(contains(msg, "\n"));
  }
  msg = error_of([&] { pfc::read_document(dir.path + "/missing.json", "pfc.samples", 1); });
  CHECK(contains(msg, "missing.json"));
}

TEST_CASE("envelope: a file made for another mesh is refused by its fingerprint", "[envelope]") {
  const std::string path = "made.json";
  const pfc::MeshInfo a = pfc::mesh_info(pfc::make_icosphere(1.0, 2));
  pfc::Mesh moved = pfc::make_icosphere(1.0, 2);
  auto p = moved.point(moved.vertex_handle(0));
  p[1] += 0.01;
  moved.set_point(moved.vertex_handle(0), p);
  const pfc::MeshInfo b = pfc::mesh_info(moved);
  REQUIRE(a.n_vertices == b.n_vertices);
  REQUIRE(a.n_faces == b.n_faces);
  const json doc = pfc::make_envelope("pfc.test", 1, producer(), &a);
  CHECK_NOTHROW(pfc::check_mesh(doc, a, path));
  const std::string msg = error_of([&] { pfc::check_mesh(doc, b, path); });
  INFO(msg);
  CHECK(contains(msg, path));
  CHECK(contains(msg, "another mesh"));
  CHECK(contains(msg, a.fingerprint));
  CHECK(contains(msg, b.fingerprint));
  // Counts alone are checked too, and a missing mesh block is refused.
  json counts = doc;
  counts["mesh"]["n_faces"] = a.n_faces + 1;
  CHECK_THROWS_AS(pfc::check_mesh(counts, a, path), pfc::Error);
  const json none = pfc::make_envelope("pfc.test", 1, producer(), nullptr);
  CHECK(contains(error_of([&] { pfc::check_mesh(none, a, path); }), "mesh"));
}

TEST_CASE("envelope: NaN and infinity are never written, not even as null", "[envelope]") {
  TempDir dir;
  const std::string path = dir.path + "/t.json";
  spit(path, "old");
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()}) {
    INFO("value " << bad);
    json doc = pfc::make_envelope("pfc.test", 1, producer(), nullptr);
    doc["payload"] = {{"list", {1.0, bad, 2.0}}};
    CHECK_THROWS_AS(pfc::write_document(path, doc), pfc::Error);
    CHECK(slurp(path) == "old");  // the old file stays whole
    CHECK_FALSE(tmp_left(dir.path));
    std::string text;
    {
      pfc_test::StdoutTo capture;
      CHECK_THROWS_AS(pfc::write_document("-", doc), pfc::Error);
      text = capture.text();
    }
    CHECK_FALSE(contains(text, "null"));
    CHECK_FALSE(contains(text, "nan"));
  }
}

TEST_CASE("envelope: require names the file and the key", "[envelope]") {
  const json obj = {{"a", 1}};
  CHECK(pfc::require(obj, "a", "f.json") == 1);
  const std::string msg = error_of([&] { pfc::require(obj, "scale", "f.json"); });
  CHECK(contains(msg, "f.json"));
  CHECK(contains(msg, "scale"));
  CHECK(contains(error_of([&] { pfc::require(obj, "scale", "-"); }), "stdin"));
  CHECK_THROWS_AS(pfc::require(json::array(), "a", "f.json"), pfc::Error);
}
