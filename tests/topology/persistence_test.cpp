// Tests of common/topology/persistence.h against a brute-force boundary-matrix reduction.
#include <catch2/catch.hpp>

#include "io/envelope.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "core/error.h"
#include "io/mesh_io.h"
#include "topology/critical.h"
#include "topology/persistence.h"

// Test shapes and fields, defined in topology/critical_test.cpp.
namespace pfc::morse_test {
struct Shape {
  std::string name;
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<int, 3>> triangles;
};
Shape make_icosphere(int levels);
Shape make_torus(int nu, int nv);
Shape make_disk(int n);
Shape make_annulus(int nu, int nr);
Shape make_union(const Shape& a, const Shape& b);
std::vector<Shape> small_shapes();
std::vector<std::pair<std::string, std::vector<double>>> test_fields(const Shape& s, unsigned seed);
std::vector<double> angle_defect(const Mesh& mesh);
std::vector<std::string> tosca_files();
}  // namespace pfc::morse_test

using namespace pfc;
using namespace pfc::morse_test;

namespace {

// (type, birth cell, death cell or -1): what identifies a pair.
using PairId = std::tuple<int, int, int>;

// The pairs of the lower-star filtration of `field` by Z2 column reduction of
// the boundary matrix, all cells sorted by key (ranks of their vertices,
// descending, lexicographic). Returns the pairs as in compute_persistence
// (min: vertex-edge; max: triangle-edge) and the essential edges.
std::pair<std::set<PairId>, std::set<int>> reduce_boundary_matrix(const CellComplex& c,
                                                                  const std::vector<double>& field) {
  const std::vector<int> rank = vertex_ranks(field);
  struct Cell {
    int dim, id;
    std::vector<int> key;
  };
  std::vector<Cell> cells;
  auto key_of = [&](std::vector<int> verts) {
    for (int& v : verts) v = rank[v];
    std::sort(verts.begin(), verts.end(), std::greater<int>());
    return verts;
  };
  for (int v = 0; v < c.n_vertices; ++v) cells.push_back({0, v, key_of({v})});
  for (int e = 0; e < c.n_edges(); ++e)
    cells.push_back({1, e, key_of({c.edges[e][0], c.edges[e][1]})});
  for (int t = 0; t < c.n_triangles(); ++t)
    cells.push_back({2, t, key_of({c.triangles[t][0], c.triangles[t][1], c.triangles[t][2]})});
  std::sort(cells.begin(), cells.end(), [](const Cell& a, const Cell& b) { return a.key < b.key; });
  const int n = static_cast<int>(cells.size());
  std::map<std::pair<int, int>, int> pos;  // (dim, id) -> filtration index
  for (int i = 0; i < n; ++i) pos[{cells[i].dim, cells[i].id}] = i;

  std::vector<std::vector<int>> column(static_cast<size_t>(n));  // sorted row indices
  for (int j = 0; j < n; ++j) {
    const Cell& cell = cells[j];
    if (cell.dim == 1)
      for (int v : c.edges[cell.id]) column[j].push_back(pos.at({0, v}));
    if (cell.dim == 2)
      for (int e : c.triangle_edges[cell.id]) column[j].push_back(pos.at({1, e}));
    std::sort(column[j].begin(), column[j].end());
  }
  std::vector<int> owner(static_cast<size_t>(n), -1);  // row -> column with that lowest one
  std::vector<char> paired(static_cast<size_t>(n), 0);
  std::set<PairId> pairs;
  for (int j = 0; j < n; ++j) {
    auto& col = column[j];
    while (!col.empty() && owner[col.back()] >= 0) {
      std::vector<int> sum;
      const auto& other = column[owner[col.back()]];
      std::set_symmetric_difference(col.begin(), col.end(), other.begin(), other.end(),
                                    std::back_inserter(sum));
      col.swap(sum);
    }
    if (col.empty()) continue;
    const int i = col.back();
    owner[i] = j;
    paired[i] = paired[j] = 1;
    if (cells[j].dim == 1) pairs.insert({0, cells[i].id, cells[j].id});
    if (cells[j].dim == 2) pairs.insert({1, cells[j].id, cells[i].id});
  }
  std::set<int> essential_edges;
  for (int i = 0; i < n; ++i) {
    if (paired[i]) continue;
    if (cells[i].dim == 0) pairs.insert({0, cells[i].id, -1});
    if (cells[i].dim == 1) essential_edges.insert(cells[i].id);
    if (cells[i].dim == 2) pairs.insert({1, cells[i].id, -1});
  }
  return {pairs, essential_edges};
}

std::set<PairId> pair_ids(const PersistenceResult& r) {
  std::set<PairId> ids;
  for (const auto& p : r.pairs) ids.insert({p.type, p.birth_cell, p.essential ? -1 : p.death_cell});
  return ids;
}

std::set<int> edge_ids(const PersistenceResult& r) {
  std::set<int> ids;
  for (const auto& s : r.essential_saddles) ids.insert(s.edge);
  return ids;
}

// The highest vertex of a set of vertices in the (value, id) order.
int top_vertex(const std::vector<int>& rank, std::initializer_list<int> vs) {
  int best = -1;
  for (int v : vs)
    if (best < 0 || rank[v] > rank[best]) best = v;
  return best;
}

// Checks values and vertices of every pair against the complex and the field.
void check_pair_values(const CellComplex& c, const std::vector<double>& field,
                       const PersistenceResult& r) {
  const std::vector<int> rank = vertex_ranks(field);
  int bad = 0;
  for (const auto& p : r.pairs) {
    int birth = p.birth_cell;
    if (p.type == 1) {
      const auto& tv = c.triangles[p.birth_cell];
      birth = top_vertex(rank, {tv[0], tv[1], tv[2]});
    }
    if (p.birth_vertex != birth || p.birth_value != field[birth]) ++bad;
    if (p.essential) {
      if (p.death_cell != -1 || p.death_vertex != -1) ++bad;
      continue;
    }
    const int death = top_vertex(rank, {c.edges[p.death_cell][0], c.edges[p.death_cell][1]});
    if (p.death_vertex != death || p.death_value != field[death]) ++bad;
    if (p.persistence != std::abs(p.death_value - p.birth_value)) ++bad;
    if (!(p.persistence >= 0)) ++bad;
  }
  CHECK(bad == 0);
}

// Full union-find (non-trivial pairs), Morse-complex union-find and the
// critical cells of ProcessLowerStars agree.
void check_morse_routes(const CellComplex& c, const std::vector<double>& field) {
  const MorseResult m = process_lower_stars(c, field);
  const PersistenceResult full = compute_persistence(c, field);
  const PersistenceResult morse = compute_persistence(m);
  CHECK(pair_ids(full) == pair_ids(morse));
  CHECK(full.essential_saddles.size() == morse.essential_saddles.size());
  CHECK(edge_ids(full) == edge_ids(morse));
  REQUIRE(full.pairs.size() == morse.pairs.size());
  int bad = 0;
  for (size_t i = 0; i < full.pairs.size(); ++i) {
    const auto &a = full.pairs[i], &b = morse.pairs[i];
    if (a.birth_vertex != b.birth_vertex || a.death_vertex != b.death_vertex ||
        a.birth_value != b.birth_value || a.death_value != b.death_value ||
        a.persistence != b.persistence || a.essential != b.essential)
      ++bad;
  }
  CHECK(bad == 0);
  // Critical cells = the cells of non-trivial pairs plus the essential ones.
  std::set<std::pair<int, int>> from_pairs, critical;
  for (const auto& p : full.pairs) {
    from_pairs.insert({p.type == 0 ? 0 : 2, p.birth_cell});
    if (!p.essential) from_pairs.insert({1, p.death_cell});
  }
  for (const auto& s : full.essential_saddles) from_pairs.insert({1, s.edge});
  for (const auto& cc : m.critical) critical.insert({cc.dim, cc.id});
  CHECK(from_pairs.size() == m.critical.size());
  CHECK(from_pairs == critical);
}

CellComplex complex_of(const Shape& s) {
  return build_complex(static_cast<int>(s.points.size()), s.triangles);
}

}  // namespace

TEST_CASE("persistence: pairs equal a brute-force boundary-matrix reduction", "[persistence]") {
  std::vector<Shape> shapes = small_shapes();
  shapes.push_back(make_icosphere(3));
  shapes.push_back(make_torus(14, 9));
  shapes.push_back(make_union(make_annulus(16, 5), make_disk(12)));
  unsigned seed = 100;
  for (const Shape& s : shapes) {
    const CellComplex c = complex_of(s);
    for (const auto& [name, field] : test_fields(s, seed++)) {
      INFO(s.name << " field " << name);
      const auto [expected, essential_edges] = reduce_boundary_matrix(c, field);
      const PersistenceResult all = compute_persistence(c, field, /*include_trivial=*/true);
      CHECK(pair_ids(all) == expected);
      CHECK(edge_ids(all) == essential_edges);
      check_pair_values(c, field, all);
      // Without the trivial pairs: exactly those whose cells have different highest vertices.
      const PersistenceResult nontrivial = compute_persistence(c, field);
      std::set<PairId> kept;
      for (const auto& p : all.pairs)
        if (p.essential || p.birth_vertex != p.death_vertex)
          kept.insert({p.type, p.birth_cell, p.essential ? -1 : p.death_cell});
      CHECK(pair_ids(nontrivial) == kept);
    }
  }
}

TEST_CASE("persistence: Morse complex and critical cells agree with the full filtration",
          "[persistence]") {
  std::vector<Shape> shapes = small_shapes();
  shapes.push_back(make_icosphere(4));
  shapes.push_back(make_torus(60, 30));
  shapes.push_back(make_union(make_annulus(50, 20), make_disk(40)));
  unsigned seed = 200;
  for (const Shape& s : shapes) {
    const CellComplex c = complex_of(s);
    for (const auto& [name, field] : test_fields(s, seed++)) {
      INFO(s.name << " field " << name);
      check_morse_routes(c, field);
    }
  }
}

TEST_CASE("persistence: essential classes and boundary", "[persistence]") {
  // Torus: one essential min, one essential max, two essential saddles.
  const Shape t = make_torus(20, 12);
  std::vector<double> h;
  for (const auto& p : t.points) h.push_back(p[0] + 0.01 * p[1] + 0.001 * p[2]);
  PersistenceResult r = compute_persistence(complex_of(t), h);
  CHECK(r.essential_saddles.size() == 2);
  int n_essential = 0;
  for (const auto& p : r.pairs) {
    if (!p.essential) continue;
    ++n_essential;
    CHECK(p.persistence == Approx(*std::max_element(h.begin(), h.end()) -
                                  *std::min_element(h.begin(), h.end())));
  }
  CHECK(n_essential == 2);
  // Annulus: the maxima all die (at the boundary), one essential saddle (two loops).
  const Shape a = make_annulus(12, 4);
  std::vector<double> f;
  for (const auto& p : a.points) f.push_back(std::sin(3 * p[0]) + p[1] * p[1]);
  r = compute_persistence(complex_of(a), f);
  CHECK(r.essential_saddles.size() == 1);
  for (const auto& p : r.pairs) {
    if (p.type == 1) CHECK_FALSE(p.essential);
    if (p.type == 0 && p.essential) CHECK(p.birth_value == *std::min_element(f.begin(), f.end()));
  }
}

TEST_CASE("persistence: f = xyz on the unit sphere", "[persistence]") {
  // 4 minima at -1/(3 sqrt 3), 4 maxima at +1/(3 sqrt 3), 6 saddles at 0:
  // beyond the essential ones, 3 minima and 3 maxima of persistence 1/(3 sqrt 3).
  const Shape s = make_icosphere(4);
  std::vector<double> f;
  for (const auto& p : s.points) f.push_back(p[0] * p[1] * p[2]);
  const CellComplex c = complex_of(s);
  const PersistenceResult r = compute_persistence(c, f);
  const double extreme = 1.0 / (3.0 * std::sqrt(3.0)), tol = 0.005;
  int finite[2] = {0, 0}, essential[2] = {0, 0};
  for (const auto& p : r.pairs) {
    if (p.persistence < 0.05) continue;  // mesh-resolution noise, if any
    if (p.essential) {
      ++essential[p.type];
      CHECK(p.persistence == Approx(2 * extreme).margin(2 * tol));
    } else {
      ++finite[p.type];
      CHECK(p.persistence == Approx(extreme).margin(tol));
      CHECK(p.death_value == Approx(0.0).margin(tol));
    }
    CHECK(std::abs(p.birth_value) == Approx(extreme).margin(tol));
    CHECK((p.type == 0) == (p.birth_value < 0));
  }
  CHECK(finite[0] == 3);
  CHECK(finite[1] == 3);
  CHECK(essential[0] == 1);
  CHECK(essential[1] == 1);
  // Selection with kappa relative to the 1%-99% range of the field: the 8 extrema.
  PersistenceParams params;
  const double scale = field_scale(f, params);
  CHECK(scale > extreme);
  CHECK(scale < 2 * extreme);
  params.kappa = 0.1;
  const std::vector<PersistentFeature> features = select_features(r, scale, params);
  CHECK(features.size() == 8);
  for (size_t i = 1; i < features.size(); ++i) {
    const bool ordered =
        features[i - 1].persistence > features[i].persistence ||
        (features[i - 1].persistence == features[i].persistence &&
         features[i - 1].vertex < features[i].vertex);
    CHECK(ordered);
  }
}

TEST_CASE("persistence: the scale is robust to outliers", "[persistence]") {
  std::vector<double> f;
  for (int i = 0; i <= 1000; ++i) f.push_back(i * 0.001);  // uniform on [0, 1]
  PersistenceParams params;
  CHECK(field_scale(f, params) == Approx(0.98));
  f[500] = 1e6;  // one outlier vertex
  CHECK(field_scale(f, params) == Approx(0.98).epsilon(0.01));
  params.scale_low_quantile = 0.0;
  params.scale_high_quantile = 1.0;
  CHECK(field_scale(f, params) == Approx(1e6));
  CHECK(field_scale(std::vector<double>(10, 3.0), params) == 1.0);  // constant field
  params.scale_low_quantile = 0.9;
  params.scale_high_quantile = 0.1;
  CHECK_THROWS_AS(field_scale(f, params), pfc::Error);
}

TEST_CASE("persistence: feature selection and separation", "[persistence]") {
  PersistenceResult r;
  auto add = [&](int type, int vertex, double value, double pers, bool ess) {
    PersistencePair p;
    p.type = type;
    p.birth_vertex = p.birth_cell = vertex;
    p.birth_value = value;
    p.persistence = pers;
    p.essential = ess;
    r.pairs.push_back(p);
  };
  add(0, 5, -1.0, 2.0, true);
  add(0, 3, -0.5, 0.3, false);
  add(0, 4, -0.5, 0.3, false);
  add(0, 9, -0.1, 0.05, false);  // exactly kappa * scale: not kept (strictly above)
  add(1, 7, 1.0, 0.8, false);
  add(1, 8, 0.9, 0.01, false);
  PersistenceParams params;
  params.kappa = 0.05;
  std::vector<PersistentFeature> fs = select_features(r, 1.0, params);
  REQUIRE(fs.size() == 4);
  CHECK(fs[0].vertex == 5);
  CHECK(fs[0].persistence == 2.0);
  CHECK(fs[1].vertex == 7);
  CHECK(fs[1].type == 1);
  CHECK(fs[2].vertex == 3);
  CHECK(fs[3].vertex == 4);
  // kappa is relative: doubling the scale halves the persistence.
  fs = select_features(r, 2.0, params);
  CHECK(fs[0].persistence == 1.0);
  // Separation: vertex 4 sits next to 3 (same type) and goes; 7 (a maximum) stays.
  std::vector<std::array<double, 3>> pos(10, {{0, 0, 0}});
  pos[3] = {{1, 0, 0}};
  pos[4] = {{1.05, 0, 0}};
  pos[5] = {{5, 0, 0}};
  pos[7] = {{1, 0.01, 0}};
  params.min_separation = 0.1;
  fs = select_features(r, 1.0, params, pos);
  REQUIRE(fs.size() == 3);
  CHECK(fs[2].vertex == 3);
  CHECK(fs[1].vertex == 7);
  CHECK_THROWS_AS(select_features(r, 1.0, params), pfc::Error);  // positions needed
}

TEST_CASE("persistence: Morse complex agrees with the full filtration on TOSCA",
          "[persistence][tosca]") {
  for (const std::string& path : tosca_files()) {
    INFO(path);
    const Mesh mesh = read_mesh(path);
    const CellComplex c = build_complex(mesh);
    const std::vector<double> k = angle_defect(mesh);
    check_morse_routes(c, k);
  }
}

namespace {

// The shape as a pfc::Mesh (same vertex ids).
Mesh mesh_of(const Shape& s) {
  Mesh mesh;
  for (const auto& p : s.points) mesh.add_vertex(Mesh::Point(p[0], p[1], p[2]));
  for (const auto& t : s.triangles)
    mesh.add_face(Mesh::VertexHandle(t[0]), Mesh::VertexHandle(t[1]), Mesh::VertexHandle(t[2]));
  return mesh;
}

// Runs a shell command; returns its exit status.
int run(const std::string& command) {
  const int rc = std::system(command.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("persistence: pfc.critical round trip keeps the pairs", "[persistence]") {
  unsigned seed = 300;
  for (const Shape& s : {make_icosphere(2), make_union(make_torus(9, 6), make_annulus(10, 3))}) {
    const Mesh mesh = mesh_of(s);
    const CellComplex c = build_complex(mesh);
    for (const auto& [name, field] : test_fields(s, seed++)) {
      INFO(s.name << " field " << name);
      const MorseResult m = process_lower_stars(c, field);
      nlohmann::json doc = nlohmann::json::object();
      doc["mesh"] = pfc::to_json(pfc::mesh_info(mesh));
      add_critical_payload(doc, c, m, field, name, mesh);
      const CriticalDocument back = critical_from_json(nlohmann::json::parse(doc.dump()), "x");
      CHECK(back.field == field);
      CHECK(back.field_name == name);
      const PersistenceResult a = compute_persistence(m), b = compute_persistence(back.morse);
      REQUIRE(a.pairs.size() == b.pairs.size());
      for (size_t i = 0; i < a.pairs.size(); ++i) {
        CHECK(a.pairs[i].birth_vertex == b.pairs[i].birth_vertex);
        CHECK(a.pairs[i].death_vertex == b.pairs[i].death_vertex);
        CHECK(a.pairs[i].persistence == b.pairs[i].persistence);
      }
      CHECK(a.essential_saddles.size() == b.essential_saddles.size());
      for (const auto& cc : m.critical) {
        const auto p = mesh.point(Mesh::VertexHandle(cc.vertex));
        CHECK(back.positions[cc.vertex][0] == p[0]);
      }
    }
  }
  nlohmann::json bad = {{"field", {{"name", "f"}, {"values", {1.0, 2.0}}}},
                        {"components", nlohmann::json::array()},
                        {"critical", {{{"dim", 1}, {"vertex", 0}, {"value", 1.0}}}}};
  CHECK_THROWS_AS(critical_from_json(bad, "x"), pfc::Error);
}

TEST_CASE("persistence: pfc-critical and pfc-persistence command lines", "[persistence][cli]") {
  const std::string bin = PFC_BIN_DIR;
  const std::string crit = bin + "/pfc-critical", pers = bin + "/pfc-persistence";
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("pfc_persistence_cli_" + std::to_string(::getpid()))).string();
  std::filesystem::create_directories(dir);
  CHECK(run(crit + " --help > " + dir + "/help.txt") == 0);
  CHECK(slurp(dir + "/help.txt").find("--field") != std::string::npos);
  CHECK(run(pers + " --help > " + dir + "/help.txt") == 0);
  CHECK(slurp(dir + "/help.txt").find("RELATIVE TO THE SCALE") != std::string::npos);
  CHECK(run(crit + " --no-such-flag 2> /dev/null") == 2);
  CHECK(run(pers + " --kappa -1 2> /dev/null") == 2);
  CHECK(run(crit + " " + dir + "/missing.ply 2> " + dir + "/err.txt") == 1);
  CHECK(slurp(dir + "/err.txt").rfind("pfc-critical: error: ", 0) == 0);

  // A sphere with f = xyz as the curvature PLY; file input equals stdin input.
  const Shape s = make_icosphere(3);
  std::vector<double> f;
  for (const auto& p : s.points) f.push_back(p[0] * p[1] * p[2]);
  const Mesh mesh = mesh_of(s);
  write_mesh_ply(dir + "/s.ply", mesh, {{"gauss_curv", f}}, "gauss_curv", false);
  REQUIRE(run(crit + " -q " + dir + "/s.ply -o " + dir + "/a.json") == 0);
  REQUIRE(run(crit + " -q - < " + dir + "/s.ply > " + dir + "/b.json") == 0);
  auto payload = [](const std::string& path) {
    nlohmann::json j = nlohmann::json::parse(slurp(path));
    j.erase("producer");
    return j;
  };
  CHECK(payload(dir + "/a.json") == payload(dir + "/b.json"));
  CHECK(run(crit + " -q --field nope " + dir + "/s.ply > /dev/null 2>&1") == 1);
  // The pipe, with the mesh check.
  REQUIRE(run("cat " + dir + "/s.ply | " + crit + " -q - | " + pers + " -q --kappa 0.1 --mesh " +
              dir + "/s.ply - > " + dir + "/p.json") == 0);
  const nlohmann::json p = nlohmann::json::parse(slurp(dir + "/p.json"));
  CHECK(p["format"] == "pfc.persistence");
  CHECK(p["features"].size() == 8);
  for (const auto& feat : p["features"]) {
    CHECK(feat["vertex"].is_number_integer());
    CHECK((feat["type"] == "min" || feat["type"] == "max"));
    CHECK(feat["persistence"].get<double>() > 0.1);
  }
  CHECK(p["mesh"] == nlohmann::json::parse(slurp(dir + "/a.json"))["mesh"]);
  // Another mesh's fingerprint is refused.
  write_mesh_ply(dir + "/t.ply", mesh_of(make_icosphere(2)), {{"gauss_curv", std::vector<double>(162, 0.0)}},
                 "gauss_curv", false);
  CHECK(run(pers + " -q --mesh " + dir + "/t.ply " + dir + "/a.json > /dev/null 2>&1") == 1);
  std::filesystem::remove_all(dir);
}
