// Tests of common/topology/critical.h: ProcessLowerStars on shapes built in code and on TOSCA.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "geometry/curvature.h"
#include "core/error.h"
#include "io/mesh_io.h"
#include "topology/critical.h"
#include "test_support.h"
#include "stages/messy_mesh.h"
#include "synthetic/shape.h"
#include "topology/persistence.h"

namespace pfc::morse_test {

// A triangle soup with positions (mesh units); vertex ids 0-based.
struct Shape {
  std::string name;
  std::vector<std::array<double, 3>> points;  // #V
  std::vector<std::array<int, 3>> triangles;  // #F
};

// Icosahedron subdivided `levels` times, on the unit sphere.
Shape make_icosphere(int levels) {
  Shape s;
  s.name = "icosphere" + std::to_string(levels);
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  s.points = {{-1, t, 0}, {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
              {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  s.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  auto normalize = [](std::array<double, 3> p) {
    const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return std::array<double, 3>{{p[0] / n, p[1] / n, p[2] / n}};
  };
  for (auto& p : s.points) p = normalize(p);
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const auto& p = s.points[a];
      const auto& q = s.points[b];
      s.points.push_back(normalize({{p[0] + q[0], p[1] + q[1], p[2] + q[2]}}));
      const int id = static_cast<int>(s.points.size()) - 1;
      mid[key] = id;
      return id;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& tri : s.triangles) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]),
                c = midpoint(tri[2], tri[0]);
      next.push_back({{tri[0], a, c}});
      next.push_back({{tri[1], b, a}});
      next.push_back({{tri[2], c, b}});
      next.push_back({{a, b, c}});
    }
    s.triangles = next;
  }
  return s;
}

// Torus with radii 2 and 0.7, nu x nv quads split in two (genus 1, chi = 0).
Shape make_torus(int nu, int nv) {
  Shape s;
  s.name = "torus";
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      s.points.push_back({{(2 + 0.7 * std::cos(v)) * std::cos(u),
                           (2 + 0.7 * std::cos(v)) * std::sin(u), 0.7 * std::sin(v)}});
    }
  auto id = [&](int i, int j) { return (i % nu) * nv + (j % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      s.triangles.push_back({{id(i, j), id(i + 1, j), id(i + 1, j + 1)}});
      s.triangles.push_back({{id(i, j), id(i + 1, j + 1), id(i, j + 1)}});
    }
  return s;
}

// A flat n x n vertex grid on [0,1]^2 (a disk: one boundary loop, chi = 1).
Shape make_disk(int n) {
  Shape s;
  s.name = "disk";
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      s.points.push_back({{static_cast<double>(i) / (n - 1), static_cast<double>(j) / (n - 1), 0}});
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      const int a = i * n + j, b = (i + 1) * n + j, c = (i + 1) * n + j + 1, d = i * n + j + 1;
      s.triangles.push_back({{a, b, c}});
      s.triangles.push_back({{a, c, d}});
    }
  return s;
}

// An annulus: nr rings of nu vertices (two boundary loops, chi = 0).
Shape make_annulus(int nu, int nr) {
  Shape s;
  s.name = "annulus";
  for (int r = 0; r < nr; ++r)
    for (int i = 0; i < nu; ++i) {
      const double rad = 1.0 + r * 0.5, a = 2 * M_PI * i / nu;
      s.points.push_back({{rad * std::cos(a), rad * std::sin(a), 0.1 * r}});
    }
  for (int r = 0; r + 1 < nr; ++r)
    for (int i = 0; i < nu; ++i) {
      const int a = r * nu + i, b = r * nu + (i + 1) % nu, c = (r + 1) * nu + (i + 1) % nu,
                d = (r + 1) * nu + i;
      s.triangles.push_back({{a, b, c}});
      s.triangles.push_back({{a, c, d}});
    }
  return s;
}

// Disjoint union of two shapes (the second one's ids shifted), moved apart.
Shape make_union(const Shape& a, const Shape& b) {
  Shape s = a;
  s.name = a.name + "+" + b.name;
  const int off = static_cast<int>(a.points.size());
  for (auto p : b.points) s.points.push_back({{p[0] + 10, p[1], p[2]}});
  for (auto t : b.triangles) s.triangles.push_back({{t[0] + off, t[1] + off, t[2] + off}});
  return s;
}

// The small test shapes (each <= a few hundred cells) every test runs on.
std::vector<Shape> small_shapes() {
  return {make_icosphere(1), make_torus(7, 5), make_disk(6), make_annulus(8, 3),
          make_union(make_icosphere(1), make_disk(5)), make_union(make_torus(5, 4), make_annulus(6, 2))};
}

// Fields on a shape (#V values each): coordinates, a smooth mix, random
// values, and random values with many ties (tie-breaking by vertex id).
std::vector<std::pair<std::string, std::vector<double>>> test_fields(const Shape& s, unsigned seed) {
  std::vector<std::pair<std::string, std::vector<double>>> fields;
  const size_t n = s.points.size();
  std::vector<double> x(n), mix(n), rnd(n), ties(n), constant(n, 1.5);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::uniform_int_distribution<int> small(0, 2);
  for (size_t i = 0; i < n; ++i) {
    const auto& p = s.points[i];
    x[i] = p[0];
    mix[i] = std::sin(3 * p[0]) * std::cos(2 * p[1]) + 0.3 * p[2];
    rnd[i] = uni(rng);
    ties[i] = small(rng);
  }
  fields.emplace_back("x", x);
  fields.emplace_back("mix", mix);
  fields.emplace_back("random", rnd);
  fields.emplace_back("ties", ties);
  fields.emplace_back("constant", constant);
  return fields;
}

// Angle defect at each vertex (2 pi, or pi on the boundary, minus the angle sum), radians.
std::vector<double> angle_defect(const Mesh& mesh) {
  std::vector<double> k(mesh.n_vertices(), 0.0);
  for (auto v : mesh.vertices()) k[v.idx()] = mesh.is_boundary(v) ? M_PI : 2 * M_PI;
  for (auto f : mesh.faces()) {
    std::array<Mesh::Point, 3> p;
    std::array<int, 3> id;
    int i = 0;
    for (auto v : mesh.fv_range(f)) {
      p[i] = mesh.point(v);
      id[i++] = v.idx();
    }
    for (int c = 0; c < 3; ++c) {
      const auto a = (p[(c + 1) % 3] - p[c]).normalized(), b = (p[(c + 2) % 3] - p[c]).normalized();
      k[id[c]] -= std::acos(std::max(-1.0, std::min(1.0, a.dot(b))));
    }
  }
  return k;
}

// The TOSCA OFF files, sorted; empty (with a WARN, or a FAIL when CI=true) if missing.
std::vector<std::string> tosca_files() {
  std::vector<std::string> files;
  const std::filesystem::path dir = std::filesystem::path(pfc_test::data_path("tosca"));
  std::error_code ec;
  if (std::filesystem::is_directory(dir, ec))
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
      if (entry.path().extension() == ".off") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) pfc_test::report_missing_data("TOSCA meshes (*.off) in " + dir.string());
  return files;
}

// Checks the discrete gradient of `m` on `c`: every cell critical or paired
// exactly once, pairs are face/coface in one lower star, counts add up to chi.
void check_gradient(const CellComplex& c, const std::vector<double>& field, const MorseResult& m) {
  const int nv = c.n_vertices, ne = c.n_edges(), nt = c.n_triangles();
  const std::vector<int> rank = vertex_ranks(field);
  auto top = [&](std::initializer_list<int> vs) {
    int best = -1;
    for (int v : vs)
      if (best < 0 || rank[v] > rank[best]) best = v;
    return best;
  };
  REQUIRE(static_cast<int>(m.critical_index.size()) == nv + ne + nt);
  int bad = 0;
  for (int v = 0; v < nv; ++v) {
    const bool crit = m.critical_index[v] >= 0, paired = m.vertex_edge[v] >= 0;
    if (crit == paired) ++bad;
    if (paired) {
      const int e = m.vertex_edge[v];
      if (m.edge_vertex[e] != v) ++bad;
      if (c.edges[e][0] != v && c.edges[e][1] != v) ++bad;
      if (top({c.edges[e][0], c.edges[e][1]}) != v) ++bad;
    }
  }
  for (int e = 0; e < ne; ++e) {
    const int uses = (m.critical_index[nv + e] >= 0) + (m.edge_vertex[e] >= 0) + (m.edge_triangle[e] >= 0);
    if (uses != 1) ++bad;
    const int t = m.edge_triangle[e];
    if (t >= 0) {
      if (m.triangle_edge[t] != e) ++bad;
      const auto& te = c.triangle_edges[t];
      if (std::find(te.begin(), te.end(), e) == te.end()) ++bad;
      const auto& tv = c.triangles[t];
      if (top({tv[0], tv[1], tv[2]}) != top({c.edges[e][0], c.edges[e][1]})) ++bad;
    }
  }
  for (int t = 0; t < nt; ++t) {
    const bool crit = m.critical_index[nv + ne + t] >= 0, paired = m.triangle_edge[t] >= 0;
    if (crit == paired) ++bad;
    if (paired && m.edge_triangle[m.triangle_edge[t]] != t) ++bad;
  }
  CHECK(bad == 0);
  CHECK(m.n_minima - m.n_saddles + m.n_maxima == c.euler_characteristic());
  CHECK(m.n_minima + m.n_saddles + m.n_maxima == static_cast<int>(m.critical.size()));
  // Critical cells: highest vertex and value, down/up paths end at extrema.
  for (const CriticalCell& cc : m.critical) {
    CHECK(cc.value == field[cc.vertex]);
    CHECK(cc.cell[0] == cc.vertex);
    if (cc.dim == 1) {
      for (int k = 0; k < 2; ++k) {
        REQUIRE(cc.down[k] >= 0);
        CHECK(m.critical[cc.down[k]].dim == 0);
        if (cc.up[k] >= 0) CHECK(m.critical[cc.up[k]].dim == 2);
      }
    }
  }
}

}  // namespace pfc::morse_test

using namespace pfc;
using namespace pfc::morse_test;

TEST_CASE("morse: complex of test shapes", "[morse]") {
  const CellComplex ico = build_complex(12, make_icosphere(0).triangles);
  CHECK(ico.n_edges() == 30);
  CHECK(ico.euler_characteristic() == 2);
  for (int e = 0; e < ico.n_edges(); ++e) CHECK_FALSE(ico.is_boundary_edge(e));
  const Shape disk = make_disk(4);
  const CellComplex d = build_complex(16, disk.triangles);
  CHECK(d.euler_characteristic() == 1);
  int boundary = 0;
  for (int e = 0; e < d.n_edges(); ++e) boundary += d.is_boundary_edge(e);
  CHECK(boundary == 12);
  CHECK(build_complex(make_torus(6, 4).points.size(), make_torus(6, 4).triangles)
            .euler_characteristic() == 0);
  // Refused: a non-manifold edge, a degenerate triangle, a bad id.
  CHECK_THROWS(build_complex(5, {{{0, 1, 2}}, {{0, 1, 3}}, {{0, 1, 4}}}));
  CHECK_THROWS(build_complex(3, {{{0, 1, 1}}}));
  CHECK_THROWS(build_complex(3, {{{0, 1, 3}}}));
}

TEST_CASE("morse: Euler characteristic on test shapes", "[morse]") {
  std::vector<Shape> shapes = small_shapes();
  shapes.push_back(make_icosphere(3));
  shapes.push_back(make_torus(40, 25));
  shapes.push_back(make_disk(30));
  unsigned seed = 1;
  for (const Shape& s : shapes) {
    const CellComplex c = build_complex(static_cast<int>(s.points.size()), s.triangles);
    for (const auto& [name, field] : test_fields(s, seed++)) {
      INFO(s.name << " field " << name);
      const MorseResult m = process_lower_stars(c, field);
      check_gradient(c, field, m);
    }
  }
}

TEST_CASE("morse: analytic critical points", "[morse]") {
  // Height on a sphere: one minimum, one maximum, nothing else.
  const Shape s = make_icosphere(3);
  const CellComplex c = build_complex(static_cast<int>(s.points.size()), s.triangles);
  std::vector<double> z;
  for (const auto& p : s.points) z.push_back(p[2] + 1e-3 * p[0] + 1e-6 * p[1]);
  MorseResult m = process_lower_stars(c, z);
  CHECK(m.n_minima == 1);
  CHECK(m.n_saddles == 0);
  CHECK(m.n_maxima == 1);
  REQUIRE(m.critical.size() == 2);
  CHECK(m.critical.front().dim == 0);
  CHECK(m.critical.back().dim == 2);
  CHECK(m.critical.front().vertex == static_cast<int>(std::min_element(z.begin(), z.end()) - z.begin()));
  CHECK(m.critical.back().vertex == static_cast<int>(std::max_element(z.begin(), z.end()) - z.begin()));
  // A constant field: ties broken by vertex id, still a valid gradient.
  const std::vector<double> flat(s.points.size(), 0.0);
  m = process_lower_stars(c, flat);
  CHECK(m.critical.front().vertex == 0);
  CHECK(m.n_minima - m.n_saddles + m.n_maxima == 2);
  // Height on the torus, tilted: 1 min, 2 saddles... plus 1 max (Morse function, chi 0).
  const Shape t = make_torus(40, 24);
  const CellComplex ct = build_complex(static_cast<int>(t.points.size()), t.triangles);
  std::vector<double> h;
  for (const auto& p : t.points) h.push_back(p[0] + 0.01 * p[1] + 0.001 * p[2]);
  m = process_lower_stars(ct, h);
  CHECK(m.n_minima == 1);
  CHECK(m.n_saddles == 2);
  CHECK(m.n_maxima == 1);
  // Two components: each has its own extremes; a disk's maximum on the
  // boundary is no critical cell.
  const Shape u = make_union(make_icosphere(2), make_disk(10));
  const CellComplex cu = build_complex(static_cast<int>(u.points.size()), u.triangles);
  std::vector<double> y;
  for (const auto& p : u.points) y.push_back(p[1] + 1e-3 * p[0]);
  m = process_lower_stars(cu, y);
  CHECK(m.n_minima == 2);
  CHECK(m.n_saddles == 0);
  CHECK(m.n_maxima == 1);
  REQUIRE(m.components.size() == 2);
  CHECK(m.components[0].closed);
  CHECK_FALSE(m.components[1].closed);
  CHECK(m.components[1].max_value == Approx(1.0 + 1e-3 * 11));
}

TEST_CASE("morse: refuses a bad field", "[morse]") {
  const Shape s = make_icosphere(0);
  const CellComplex c = build_complex(12, s.triangles);
  CHECK_THROWS_AS(process_lower_stars(c, std::vector<double>(11, 0.0)), pfc::Error);
  std::vector<double> f(12, 0.0);
  f[3] = std::nan("");
  CHECK_THROWS_AS(process_lower_stars(c, f), pfc::Error);
}

TEST_CASE("morse: Euler characteristic on TOSCA", "[morse][tosca]") {
  for (const std::string& path : tosca_files()) {
    INFO(path);
    const Mesh mesh = read_mesh(path);
    const CellComplex c = build_complex(mesh);
    CHECK(c.n_vertices == static_cast<int>(mesh.n_vertices()));
    CHECK(c.n_edges() == static_cast<int>(mesh.n_edges()));
    CHECK(c.n_triangles() == static_cast<int>(mesh.n_faces()));
    const std::vector<double> k = angle_defect(mesh);
    const MorseResult m = process_lower_stars(c, k);
    check_gradient(c, k, m);
    std::vector<double> x(mesh.n_vertices());
    for (auto v : mesh.vertices()) x[v.idx()] = mesh.point(v)[0];
    check_gradient(c, x, process_lower_stars(c, x));
  }
}

TEST_CASE("morse: Euler characteristic on TOSCA with quadric-fit curvature", "[morse][tosca]") {
  // The real field on one pose per class (the fit costs about a second per mesh).
  for (const std::string& path : tosca_files()) {
    const std::string name = std::filesystem::path(path).stem().string();
    if (name != "cat0" && name != "centaur0" && name != "horse0") continue;
    INFO(path);
    const Mesh mesh = read_mesh(path);
    const CellComplex c = build_complex(mesh);
    const std::vector<double> k = compute_curvature(mesh).gauss;
    check_gradient(c, k, process_lower_stars(c, k));
  }
}

// Not a test: prints the counts per TOSCA mesh (run with "[.report]").
TEST_CASE("report: morse counts on TOSCA", "[.report]") {
  for (const std::string& path : tosca_files()) {
    const Mesh mesh = read_mesh(path);
    const CellComplex c = build_complex(mesh);
    const MorseResult m = process_lower_stars(c, angle_defect(mesh));
    std::printf("%-14s V %6d E %6d F %6d chi %3d | min %5d saddle %5d max %5d\n",
                std::filesystem::path(path).filename().c_str(), c.n_vertices, c.n_edges(),
                c.n_triangles(), c.euler_characteristic(), m.n_minima, m.n_saddles, m.n_maxima);
  }
}

namespace {

// A smooth field with a few extrema on the creature, the same value at a
// vertex whatever its id: z + 0.3 sin(2x) cos(3y).
std::vector<double> wavy_field(const pfc::Mesh& mesh) {
  std::vector<double> f;
  for (auto v : mesh.vertices()) {
    const auto p = mesh.point(v);
    f.push_back(p[2] + 0.3 * std::sin(2 * p[0]) * std::cos(3 * p[1]));
  }
  return f;
}

}  // namespace

TEST_CASE("morse: on a surface with islands and stray vertices, only the surface's cells are kept", "[morse]") {
  const pfc::Mesh surface = pfc::make_creature(0, 3);
  pfc_test::MessyParams mp;
  mp.debris_first = true;  // the surface's ids shifted by `offset`
  const pfc::Mesh messy = pfc_test::add_debris(surface, mp);
  const int offset = pfc_test::surface_offset(mp), ns = static_cast<int>(surface.n_vertices());
  const pfc::CriticalResult clean = pfc::run_critical(surface, wavy_field(surface));
  const pfc::CriticalResult r = pfc::run_critical(messy, wavy_field(messy));
  CHECK(clean.n_ignored_cells == 0);
  CHECK_FALSE(clean.components.restricts());
  CHECK(r.components.restricts());
  CHECK(r.components.n_components == 31);
  CHECK(r.components.n_stray_vertices == 1000);
  // Every stray vertex is a minimum and every island has cells: all left out.
  CHECK(r.n_ignored_cells >= 1000 + 30);
  // What is left is the clean surface's gradient, ids shifted.
  REQUIRE(r.morse.critical.size() == clean.morse.critical.size());
  CHECK(r.morse.n_minima == clean.morse.n_minima);
  CHECK(r.morse.n_saddles == clean.morse.n_saddles);
  CHECK(r.morse.n_maxima == clean.morse.n_maxima);
  for (size_t i = 0; i < r.morse.critical.size(); ++i) {
    const pfc::CriticalCell &a = r.morse.critical[i], &b = clean.morse.critical[i];
    CHECK(a.dim == b.dim);
    CHECK(a.vertex == b.vertex + offset);
    CHECK(a.vertex >= offset);
    CHECK(a.vertex < offset + ns);
    CHECK(a.down == b.down);
    CHECK(a.up == b.up);
  }
  // The persistence pairs (on the Morse complex) are the clean ones.
  const pfc::PersistenceResult pc = pfc::compute_persistence(clean.morse);
  const pfc::PersistenceResult pm = pfc::compute_persistence(r.morse);
  REQUIRE(pm.pairs.size() == pc.pairs.size());
  for (size_t i = 0; i < pm.pairs.size(); ++i) {
    CHECK(pm.pairs[i].birth_vertex == pc.pairs[i].birth_vertex + offset);
    CHECK(pm.pairs[i].persistence == pc.pairs[i].persistence);
    CHECK(pm.pairs[i].essential == pc.pairs[i].essential);
  }
}

TEST_CASE("morse: restrict_critical_cells renumbers and refuses to cut a gradient path", "[morse]") {
  const pfc::Mesh surface = pfc::make_creature(0, 3);
  const pfc::Mesh two = pfc_test::two_bodies(surface);
  const std::vector<double> field = wavy_field(two);
  const pfc::MorseResult whole = pfc::process_lower_stars(two, field);
  const int ns = static_cast<int>(surface.n_vertices());
  // Keep the second body only: its cells, renumbered from 0.
  std::vector<char> second(two.n_vertices(), 0);
  for (int v = ns; v < 2 * ns; ++v) second[v] = 1;
  pfc::MorseResult m = whole;
  const int dropped = pfc::restrict_critical_cells(m, second);
  CHECK(dropped > 0);
  CHECK(dropped + m.critical.size() == whole.critical.size());
  for (const pfc::CriticalCell& c : m.critical) {
    CHECK(c.vertex >= ns);
    if (c.dim != 1) continue;
    for (int k = 0; k < 2; ++k) {
      REQUIRE(c.down[k] >= 0);
      REQUIRE(c.down[k] < static_cast<int>(m.critical.size()));
      CHECK(m.critical[c.down[k]].dim == 0);
      if (c.up[k] >= 0) CHECK(m.critical[c.up[k]].dim == 2);
    }
  }
  CHECK(m.n_minima + m.n_saddles + m.n_maxima == static_cast<int>(m.critical.size()));
  // Keeping nothing but the vertices of one saddle cuts its paths: refused.
  std::vector<char> cut(two.n_vertices(), 0);
  for (const pfc::CriticalCell& c : whole.critical)
    if (c.dim == 1) {
      cut[c.vertex] = 1;
      break;
    }
  pfc::MorseResult m2 = whole;
  CHECK_THROWS_AS(pfc::restrict_critical_cells(m2, cut), pfc::Error);
}
