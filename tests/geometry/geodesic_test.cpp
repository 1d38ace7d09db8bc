// Tests of common/geodesic: analytic shapes (flat jittered grid, sphere),
// components and boundaries, and the TOSCA meshes against exact distances.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "test_support.h"

#include "core/error.h"
#include "geometry/geodesic.h"
#include "core/mesh.h"
#include "io/mesh_io.h"

namespace {

using pfc::Mesh;

// A (n+1) x (n+1) grid on [0,1]^2, interior vertices jittered by up to
// `jitter` grid steps, each square split along alternating diagonals.
Mesh jittered_grid(int n, double jitter, unsigned seed) {
  Mesh mesh;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  std::vector<Mesh::VertexHandle> vh;
  const double h = 1.0 / n;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      double x = i * h, y = j * h;
      if (i > 0 && i < n && j > 0 && j < n) {
        x += u(rng) * h;
        y += u(rng) * h;
      }
      vh.push_back(mesh.add_vertex(Mesh::Point(x, y, 0)));
    }
  auto id = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const auto a = vh[id(i, j)], b = vh[id(i + 1, j)], c = vh[id(i + 1, j + 1)],
                 d = vh[id(i, j + 1)];
      if ((i + j) % 2 == 0) {
        mesh.add_face(a, b, c);
        mesh.add_face(a, c, d);
      } else {
        mesh.add_face(a, b, d);
        mesh.add_face(b, c, d);
      }
    }
  return mesh;
}

// An icosphere of radius r: the icosahedron subdivided `levels` times.
Mesh icosphere(int levels, double r) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Mesh::Point> p = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      p.push_back((p[a] + p[b]) * 0.5);
      return mid[key] = static_cast<int>(p.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    for (const auto& [a, b, c] : f) {
      const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      g.push_back({a, ab, ca});
      g.push_back({b, bc, ab});
      g.push_back({c, ca, bc});
      g.push_back({ab, bc, ca});
    }
    f = g;
  }
  Mesh mesh;
  std::vector<Mesh::VertexHandle> vh;
  for (const auto& q : p) vh.push_back(mesh.add_vertex(q.normalized() * r));
  for (const auto& [a, b, c] : f) mesh.add_face(vh[a], vh[b], vh[c]);
  return mesh;
}

struct ErrorStats {
  double mean = 0, p95 = 0, max = 0;
};

// Relative errors of `d` against `ref` over the vertices with ref > 10% of max(ref).
ErrorStats relative_errors(const std::vector<double>& d, const std::vector<double>& ref) {
  const double rmax = *std::max_element(ref.begin(), ref.end());
  std::vector<double> e;
  for (size_t i = 0; i < ref.size(); ++i)
    if (ref[i] > 0.1 * rmax) e.push_back(std::abs(d[i] - ref[i]) / ref[i]);
  ErrorStats s;
  if (e.empty()) return s;
  for (double x : e) s.mean += x;
  s.mean /= e.size();
  std::sort(e.begin(), e.end());
  s.p95 = e[e.size() * 95 / 100];
  s.max = e.back();
  return s;
}

using pfc_test::data_available;

// Exact distances from sources 0, 1000, 5000, 10000, 15000 (5 x #V).
std::vector<std::vector<double>> read_reference(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<double>> ref(5);
  double x[5];
  while (in >> x[0] >> x[1] >> x[2] >> x[3] >> x[4])
    for (int k = 0; k < 5; ++k) ref[k].push_back(x[k]);
  return ref;
}

void check_against_exact(const std::string& name) {
  const std::string mesh_path = pfc_test::data_path("tosca/" + name + ".off");
  const std::string ref_path = pfc_test::data_path("reference/" + name + ".exact_geodesic.txt");
  if (!data_available({mesh_path, ref_path})) return;
  const Mesh mesh = pfc::read_mesh(mesh_path);
  const auto ref = read_reference(ref_path);
  REQUIRE(ref[0].size() == mesh.n_vertices());
  const int sources[5] = {0, 1000, 5000, 10000, 15000};
  const pfc::GeodesicSolver fmm(mesh);  // the default method
  const pfc::GeodesicSolver dijkstra(mesh, {pfc::GeodesicMethod::Dijkstra});
  std::vector<double> all, all_ref, all_dij;
  for (int k = 0; k < 5; ++k) {
    const auto d = fmm.distances({sources[k]});
    const auto dd = dijkstra.distances({sources[k]});
    const double rmax = *std::max_element(ref[k].begin(), ref[k].end());
    for (size_t i = 0; i < d.size(); ++i) {
      if (ref[k][i] > 0.1 * rmax) {
        all.push_back(d[i]);
        all_dij.push_back(dd[i]);
        all_ref.push_back(ref[k][i]);
      }
    }
  }
  // The threshold was applied per source above; all_ref is above it everywhere.
  auto stats = [&](const std::vector<double>& d) {
    std::vector<double> e;
    for (size_t i = 0; i < d.size(); ++i) e.push_back(std::abs(d[i] - all_ref[i]) / all_ref[i]);
    ErrorStats s;
    for (double x : e) s.mean += x;
    s.mean /= e.size();
    std::sort(e.begin(), e.end());
    s.p95 = e[e.size() * 95 / 100];
    s.max = e.back();
    return s;
  };
  const ErrorStats s = stats(all), sd = stats(all_dij);
  INFO(name << " default: mean " << s.mean << " p95 " << s.p95 << " max " << s.max
            << "; dijkstra: mean " << sd.mean << " p95 " << sd.p95);
  CHECK(s.mean <= 0.01);
  CHECK(s.p95 <= 0.03);
  CHECK(sd.mean > s.mean);  // the accurate method beats edge paths
}

// Adds a unit icosphere 5 units along x: a second component.
void add_far_sphere(Mesh& mesh) {
  const Mesh second = icosphere(1, 1.0);
  std::vector<Mesh::VertexHandle> vh;
  for (auto v : second.vertices()) vh.push_back(mesh.add_vertex(second.point(v) + Mesh::Point(5, 0, 0)));
  for (auto f : second.faces()) {
    std::vector<Mesh::VertexHandle> fv;
    for (auto v : second.fv_range(f)) fv.push_back(vh[v.idx()]);
    mesh.add_face(fv);
  }
}

}  // namespace

TEST_CASE("geodesic: method names round trip") {
  for (const auto& name : pfc::geodesic_method_names())
    CHECK(pfc::to_string(pfc::parse_geodesic_method(name)) == name);
  CHECK_THROWS_AS(pfc::parse_geodesic_method("bogus"), pfc::Error);
  CHECK(pfc::GeodesicParams{}.method == pfc::GeodesicMethod::FastMarching);
}

TEST_CASE("geodesic: flat jittered grid equals Euclidean distance") {
  const Mesh mesh = jittered_grid(40, 0.25, 7);
  for (const int src : {0, 20 * 41 + 20, 13 * 41 + 31}) {
    const auto p0 = mesh.point(Mesh::VertexHandle(src));
    std::vector<double> ref;
    for (auto v : mesh.vertices()) ref.push_back((mesh.point(v) - p0).norm());
    const pfc::GeodesicSolver solver(mesh);
    const auto d = solver.distances({src});
    CHECK(d[src] == 0);
    const ErrorStats s = relative_errors(d, ref);
    INFO("source " << src << ": mean " << s.mean << " p95 " << s.p95 << " max " << s.max);
    CHECK(s.mean < 0.002);
    CHECK(s.max < 0.02);
    // Dijkstra on edges is measurably longer on the same grid.
    const pfc::GeodesicSolver dij(mesh, {pfc::GeodesicMethod::Dijkstra});
    CHECK(relative_errors(dij.distances({src}), ref).mean > 0.02);
  }
}

TEST_CASE("geodesic: sphere great-circle distance") {
  const double r = 2.5;
  const Mesh mesh = icosphere(4, r);  // 2562 vertices
  const pfc::GeodesicSolver solver(mesh);
  for (const int src : {0, 100, 2000}) {
    const auto p0 = mesh.point(Mesh::VertexHandle(src)) / r;
    std::vector<double> ref;
    for (auto v : mesh.vertices())
      ref.push_back(r * std::acos(std::clamp(OpenMesh::dot(mesh.point(v) / r, p0), -1.0, 1.0)));
    const auto d = solver.distances({src});
    const ErrorStats s = relative_errors(d, ref);
    INFO("source " << src << ": mean " << s.mean << " p95 " << s.p95 << " max " << s.max);
    CHECK(s.mean < 0.01);
    CHECK(s.p95 < 0.02);
  }
}

TEST_CASE("geodesic: several components and isolated vertices are unreachable, never NaN") {
  Mesh mesh = jittered_grid(6, 0.2, 1);
  const int n1 = static_cast<int>(mesh.n_vertices());
  add_far_sphere(mesh);
  const int isolated = mesh.add_vertex(Mesh::Point(0, 0, 9)).idx();
  for (auto method : {pfc::GeodesicMethod::FastMarching, pfc::GeodesicMethod::Dijkstra}) {
    const pfc::GeodesicSolver solver(mesh, {method});
    const auto d = solver.distances({3});
    for (int i = 0; i < static_cast<int>(d.size()); ++i) {
      CHECK_FALSE(std::isnan(d[i]));
      if (i < n1) CHECK(d[i] < 10);
      else CHECK(d[i] == pfc::kUnreachable);
    }
    // Two sources, one per component: everything but the isolated vertex is reached.
    const auto d2 = solver.distances({3, n1 + 2});
    for (int i = 0; i < static_cast<int>(d2.size()); ++i)
      CHECK((i == isolated) == (d2[i] == pfc::kUnreachable));
    CHECK(solver.distances({isolated})[isolated] == 0);
    CHECK_THROWS_AS(solver.distances({-1}), pfc::Error);
  }
}

TEST_CASE("geodesic: distances_at gives the field's values at the queries, bit for bit") {
  // Two components, so some queries are unreachable; repeated and unordered queries.
  Mesh mesh = jittered_grid(8, 0.2, 3);
  const int n1 = static_cast<int>(mesh.n_vertices());
  add_far_sphere(mesh);
  const int n = static_cast<int>(mesh.n_vertices());
  const std::vector<int> queries{7, 0, n - 1, 7, n1, 40, 3};
  for (auto method : {pfc::GeodesicMethod::FastMarching, pfc::GeodesicMethod::Dijkstra}) {
    const pfc::GeodesicSolver solver(mesh, {method});
    for (const std::vector<int>& sources : {std::vector<int>{3}, std::vector<int>{3, n1 + 2}}) {
      const auto full = solver.distances(sources);
      std::vector<double> at(99, -1.0);  // resized to the queries
      solver.distances_at(sources, queries, at);
      REQUIRE(at.size() == queries.size());
      for (size_t i = 0; i < queries.size(); ++i) CHECK(at[i] == full[queries[i]]);
    }
    std::vector<double> at;
    solver.distances_at({3}, queries, at);
    CHECK(at[2] == pfc::kUnreachable);  // on the sphere
    CHECK_THROWS_AS(solver.distances_at({3}, {0, n}, at), pfc::Error);
    CHECK_THROWS_AS(solver.distances_at({-1}, {0}, at), pfc::Error);
  }
}

TEST_CASE("geodesic: add_source lowers a field to the minimum of both fields") {
  const Mesh mesh = icosphere(3, 1.0);
  const pfc::GeodesicSolver solver(mesh);
  auto dist = solver.distances({5});
  solver.add_source(300, dist);
  const auto d1 = solver.distances({5}), d2 = solver.distances({300});
  // Exactly the minimum of the two single-source fields, bit for bit.
  int lowered = 0;
  for (size_t i = 0; i < dist.size(); ++i) {
    CHECK(dist[i] == std::min(d1[i], d2[i]));
    lowered += dist[i] < d1[i];
  }
  CHECK(lowered > 100);
  // From an all-unreachable field, add_source gives exactly the single-source field.
  std::vector<double> fresh(mesh.n_vertices(), pfc::kUnreachable);
  solver.add_source(300, fresh);
  CHECK(fresh == d2);
}

TEST_CASE("geodesic: cat0 against exact distances", "[slow]") { check_against_exact("cat0"); }
TEST_CASE("geodesic: centaur0 against exact distances", "[slow]") {
  check_against_exact("centaur0");
}
TEST_CASE("geodesic: horse0 against exact distances", "[slow]") { check_against_exact("horse0"); }
