// Tests of common/sampling: farthest-point sampling on built shapes and cat0.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <random>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "geometry/geodesic.h"
#include "core/mesh.h"
#include "io/mesh_io.h"
#include "geometry/sample.h"
#include "test_support.h"
#include "stages/messy_mesh.h"
#include "synthetic/shape.h"

namespace {

using pfc::Mesh;

// A bumpy height field z = 0.1 sin(3x) cos(2y) over an n x n grid of [0,1]^2,
// vertices numbered in the order given by `order` (a permutation of the grid ids).
Mesh bumpy_patch(int n, const std::vector<int>& order) {
  const int nv = (n + 1) * (n + 1);
  std::vector<Mesh::Point> p(nv);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = double(i) / n, y = double(j) / n + 0.013 * std::sin(7.0 * i);
      p[j * (n + 1) + i] = Mesh::Point(x, y, 0.1 * std::sin(3 * x) * std::cos(2 * y));
    }
  std::vector<int> where(nv);  // grid id -> mesh vertex id
  for (int k = 0; k < nv; ++k) where[order[k]] = k;
  Mesh mesh;
  std::vector<Mesh::VertexHandle> vh;
  for (int k = 0; k < nv; ++k) vh.push_back(mesh.add_vertex(p[order[k]]));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      mesh.add_face(vh[where[a]], vh[where[b]], vh[where[c]]);
      mesh.add_face(vh[where[a]], vh[where[c]], vh[where[d]]);
    }
  return mesh;
}

std::vector<int> identity(int n) {
  std::vector<int> v(n);
  std::iota(v.begin(), v.end(), 0);
  return v;
}

// Checks the farthest-point property with the solver's own distances:
// largest distance to the nearest sample <= smallest distance between samples.
// The distance between samples j < k is that of j's field at k (an
// approximate solver is not exactly symmetric); the other direction agrees
// to within the method's error.
void check_covering(const pfc::GeodesicSolver& solver, const pfc::Sampling& s) {
  double min_pair = pfc::kUnreachable, min_pair_any = pfc::kUnreachable;
  std::vector<double> nearest(solver.n_vertices(), pfc::kUnreachable);
  for (size_t j = 0; j < s.samples.size(); ++j) {
    const auto d = solver.distances({s.samples[j]});
    for (size_t k = 0; k < s.samples.size(); ++k) {
      if (k > j) min_pair = std::min(min_pair, d[s.samples[k]]);
      if (k != j) min_pair_any = std::min(min_pair_any, d[s.samples[k]]);
    }
    for (size_t i = 0; i < d.size(); ++i) nearest[i] = std::min(nearest[i], d[i]);
  }
  CHECK(min_pair_any >= 0.98 * min_pair);
  CHECK(nearest == s.distance);  // the local updates equal the minimum of full fields
  const double cover = *std::max_element(nearest.begin(), nearest.end());
  INFO("covering radius " << cover << ", smallest distance between samples " << min_pair);
  CHECK(cover == s.covering_radius);
  CHECK(cover <= min_pair);
  CHECK(cover > 0);
}

}  // namespace

TEST_CASE("sampling: farthest points on a bumpy patch cover it and are deterministic") {
  const Mesh mesh = bumpy_patch(30, identity(31 * 31));
  for (auto method : {pfc::GeodesicMethod::FastMarching, pfc::GeodesicMethod::Dijkstra}) {
    const pfc::GeodesicSolver solver(mesh, {method});
    const auto s = pfc::farthest_point_samples(solver, mesh, {60});
    REQUIRE(s.samples.size() == 60);
    CHECK(std::set<int>(s.samples.begin(), s.samples.end()).size() == 60);
    check_covering(solver, s);
    CHECK(pfc::farthest_point_samples(solver, mesh, {60}).samples == s.samples);
    // Prefixes: asking for fewer gives the first ones.
    const auto s10 = pfc::farthest_point_samples(solver, mesh, {10});
    CHECK(std::equal(s10.samples.begin(), s10.samples.end(), s.samples.begin()));
  }
}

TEST_CASE("sampling: the samples do not depend on vertex numbering") {
  const int nv = 31 * 31;
  const Mesh a = bumpy_patch(30, identity(nv));
  std::vector<int> perm = identity(nv);
  std::mt19937 rng(3);
  std::shuffle(perm.begin(), perm.end(), rng);
  const Mesh b = bumpy_patch(30, perm);
  const auto sa = pfc::farthest_point_samples(pfc::GeodesicSolver(a), a, {40});
  const auto sb = pfc::farthest_point_samples(pfc::GeodesicSolver(b), b, {40});
  REQUIRE(sa.samples.size() == sb.samples.size());
  for (size_t k = 0; k < sa.samples.size(); ++k)
    CHECK(sb.samples[k] == std::find(perm.begin(), perm.end(), sa.samples[k]) - perm.begin());
}

TEST_CASE("sampling: every component is sampled, larger components first") {
  Mesh mesh = bumpy_patch(10, identity(11 * 11));          // area ~1
  const Mesh big = bumpy_patch(20, identity(21 * 21));     // scaled by 2 below: area ~4
  const int offset = static_cast<int>(mesh.n_vertices());
  std::vector<Mesh::VertexHandle> vh;
  for (auto v : big.vertices()) vh.push_back(mesh.add_vertex(big.point(v) * 2.0 + Mesh::Point(5, 0, 0)));
  for (auto f : big.faces()) {
    std::vector<Mesh::VertexHandle> fv;
    for (auto v : big.fv_range(f)) fv.push_back(vh[v.idx()]);
    mesh.add_face(fv);
  }
  const int isolated = mesh.add_vertex(Mesh::Point(0, 0, 7)).idx();
  const pfc::GeodesicSolver solver(mesh);
  const auto one = pfc::farthest_point_samples(solver, mesh, {1});
  REQUIRE(one.samples.size() == 1);
  CHECK(one.samples[0] >= offset);  // the larger component
  const auto s = pfc::farthest_point_samples(solver, mesh, {30});
  REQUIRE(s.samples.size() == 30);
  CHECK(s.samples[0] >= offset);
  CHECK(s.samples[1] < offset);
  int in_small = 0;
  for (int v : s.samples) {
    CHECK(v != isolated);
    in_small += v < offset;
  }
  // Farthest-point sampling spreads samples by area: about 1/5 in the small one.
  CHECK(in_small >= 3);
  CHECK(in_small <= 10);
  CHECK(s.distance[isolated] == pfc::kUnreachable);
  CHECK(std::isfinite(s.covering_radius));
  // More samples than vertices: every usable vertex once.
  const auto all = pfc::farthest_point_samples(solver, mesh, {100000});
  CHECK(all.samples.size() == mesh.n_vertices() - 1);
  CHECK(all.covering_radius == 0);
  CHECK_THROWS_AS(pfc::farthest_point_samples(solver, mesh, {0}), pfc::Error);
}

TEST_CASE("sampling: cat0 farthest points cover the surface", "[slow]") {
  const std::string path = pfc_test::data_path("tosca/cat0.off");
  if (!pfc_test::data_available(path)) return;
  const Mesh mesh = pfc::read_mesh(path);
  const pfc::GeodesicSolver solver(mesh);
  const auto s = pfc::farthest_point_samples(solver, mesh, {120});
  REQUIRE(s.samples.size() == 120);
  check_covering(solver, s);
}

namespace {

// Runs a shell command; returns its exit status.
int run(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("sampling: pfc-sample command line") {
  const std::string bin = std::string(PFC_BIN_DIR) + "/pfc-sample";
  const pfc_test::TempDir tmp;  // not the working directory: a test leaves nothing behind
  const std::string dir = tmp.path;
  const Mesh mesh = bumpy_patch(12, identity(13 * 13));
  pfc::write_mesh(dir + "/patch.off", mesh);
  CHECK(run(bin + " --help > " + dir + "/help.txt") == 0);
  CHECK(slurp(dir + "/help.txt").find("--count") != std::string::npos);
  CHECK(run(bin + " --bogus 2> /dev/null") == 2);
  CHECK(run(bin + " --count 0 " + dir + "/patch.off 2> /dev/null") == 2);
  CHECK(run(bin + " " + dir + "/missing.off 2> " + dir + "/err.txt") == 1);
  CHECK(slurp(dir + "/err.txt").rfind("pfc-sample: error: ", 0) == 0);
  REQUIRE(run(bin + " -n 20 " + dir + "/patch.off -o " + dir + "/a.json") == 0);
  REQUIRE(run(bin + " -n 20 < " + dir + "/patch.off > " + dir + "/b.json") == 0);
  const auto a = nlohmann::json::parse(slurp(dir + "/a.json"));
  const auto b = nlohmann::json::parse(slurp(dir + "/b.json"));
  CHECK(a["format"] == "pfc.samples");
  CHECK(a["samples"].size() == 20);
  CHECK(a["samples"] == b["samples"]);
  CHECK(a["mesh"] == b["mesh"]);
  const pfc::GeodesicSolver solver(pfc::read_mesh(dir + "/patch.off"));
  CHECK(a["samples"].get<std::vector<int>>() ==
        pfc::farthest_point_samples(solver, pfc::read_mesh(dir + "/patch.off"), {20}).samples);
}

TEST_CASE("sampling: pfc-sample samples only the largest component of a messy mesh") {
  const Mesh surface = pfc::make_creature(0, 3);
  pfc_test::MessyParams mp;
  mp.debris_first = true;
  const Mesh messy = pfc_test::add_debris(surface, mp);
  const int offset = pfc_test::surface_offset(mp), ns = static_cast<int>(surface.n_vertices());
  pfc::SampleParams params;
  params.count = 200;
  const pfc::SampleResult clean = pfc::run_sample(surface, params);
  const pfc::SampleResult r = pfc::run_sample(messy, params);
  CHECK(clean.has_components);
  CHECK_FALSE(clean.components.restricts());
  REQUIRE(r.has_components);
  CHECK(r.components.n_components == 31);
  CHECK(r.components.n_stray_vertices == 1000);
  // The clean surface's samples, ids shifted: islands and stray vertices change nothing.
  REQUIRE(r.samples.size() == clean.samples.size());
  for (size_t k = 0; k < r.samples.size(); ++k) CHECK(r.samples[k] == clean.samples[k] + offset);
  CHECK(r.covering_radius == clean.covering_radius);
  // On a proxy too (a coarser copy of the messy mesh): every sample on the surface.
  params.proxy_vertices = 1000;
  const pfc::SampleResult rp = pfc::run_sample(messy, params);
  REQUIRE(rp.has_proxy);
  CHECK(rp.samples.size() == 200u);
  for (int v : rp.samples) {
    CHECK(v >= offset);
    CHECK(v < offset + ns);
  }
  // farthest_point_samples with keep flags of the wrong size is refused.
  const pfc::GeodesicSolver solver(messy);
  CHECK_THROWS_AS(pfc::farthest_point_samples(solver, messy, {5}, std::vector<char>(3, 1)), pfc::Error);
}
