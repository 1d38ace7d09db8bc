// Tests of common/smoothing (Taubin smoothing and the noise estimate) and of
// pfc-smooth: what moves and what stays, no shrinking, the estimate on clean
// and noisy shapes at several resolutions, thread independence, the stage's
// pass-through copy and its refusals; on TOSCA cat when the data is there.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "synthetic/degrade.h"
#include "core/error.h"
#include "geometry/geodesic.h"
#include "core/mesh.h"
#include "core/parallel.h"
#include "io/mesh_io.h"
#include "synthetic/shape.h"
#include "geometry/smooth.h"
#include "test_support.h"

namespace {

using pfc::Mesh;

Mesh noisy(const Mesh& mesh, int level, unsigned seed = 7) {
  pfc::DegradeParams p;
  p.type = pfc::DegradeType::Noise;
  p.level = level;
  p.seed = seed;
  return pfc::degrade(mesh, p).mesh;
}

// RMS of |p| - r over the vertices (a sphere of radius r about the origin).
double radial_rms(const Mesh& mesh, double r) {
  double s = 0;
  for (auto v : mesh.vertices()) {
    const double d = mesh.point(v).norm() - r;
    s += d * d;
  }
  return std::sqrt(s / mesh.n_vertices());
}

double mean_radius(const Mesh& mesh) {
  double s = 0;
  for (auto v : mesh.vertices()) s += mesh.point(v).norm();
  return s / mesh.n_vertices();
}

using pfc_test::data_available;

}  // namespace

TEST_CASE("smoothing: parameters out of range are refused", "[smoothing]") {
  const Mesh m = pfc::make_icosphere(1.0, 2);
  pfc::SmoothParams p;
  p.iterations = -1;
  CHECK_THROWS_AS(pfc::taubin_smooth(m, p), pfc::Error);
  p = {};
  p.lambda = 0;
  CHECK_THROWS_AS(pfc::taubin_smooth(m, p), pfc::Error);
  p.lambda = 1;
  CHECK_THROWS_AS(pfc::taubin_smooth(m, p), pfc::Error);
  p = {};
  p.mu = -0.4;  // not < -lambda
  CHECK_THROWS_AS(pfc::taubin_smooth(m, p), pfc::Error);
  p.mu = -1.0;
  CHECK_THROWS_AS(pfc::taubin_smooth(m, p), pfc::Error);
  p = {};
  p.min_noise = -0.1;
  CHECK_THROWS_AS(pfc::check_smooth_params(p), pfc::Error);
  p.min_noise = std::nan("");
  CHECK_THROWS_AS(pfc::check_smooth_params(p), pfc::Error);
  p = {};
  p.spike = -1;
  CHECK_THROWS_AS(pfc::check_smooth_params(p), pfc::Error);
  p = {};
  p.spike_ratio = 0.5;
  Mesh copy = m;
  CHECK_THROWS_AS(pfc::remove_spikes(copy, p), pfc::Error);
  p = {};
  p.spike_noise = -1;
  CHECK_THROWS_AS(pfc::check_smooth_params(p), pfc::Error);
  p = {};
  p.spike_rounds = -1;
  CHECK_THROWS_AS(pfc::check_smooth_params(p), pfc::Error);
  CHECK_NOTHROW(pfc::check_smooth_params(pfc::SmoothParams{}));
}

TEST_CASE("smoothing: zero iterations change nothing; faces, counts and ids are kept", "[smoothing]") {
  const Mesh m = noisy(pfc::make_icosphere(1.0, 3), 2);
  pfc::SmoothParams p;
  p.iterations = 0;
  const Mesh same = pfc::taubin_smooth(m, p);
  for (auto v : m.vertices()) CHECK(same.point(v) == m.point(v));
  p.iterations = 5;
  const Mesh s = pfc::taubin_smooth(m, p);
  REQUIRE(s.n_vertices() == m.n_vertices());
  REQUIRE(s.n_faces() == m.n_faces());
  for (auto f : m.faces()) {
    std::vector<int> a, b;
    for (auto v : m.fv_range(f)) a.push_back(v.idx());
    for (auto v : s.fv_range(s.face_handle(f.idx()))) b.push_back(v.idx());
    CHECK(a == b);
  }
  int moved = 0;
  for (auto v : m.vertices()) moved += s.point(v) != m.point(v);
  CHECK(moved == static_cast<int>(m.n_vertices()));
}

TEST_CASE("smoothing: a noisy sphere gets close to the sphere again and does not shrink", "[smoothing]") {
  const double r = 1.0;
  const Mesh clean = pfc::make_icosphere(r, 4);  // 2562 vertices
  const Mesh m = noisy(clean, 3);
  const double before = radial_rms(m, r);
  pfc::SmoothParams p;
  const Mesh s = pfc::taubin_smooth(m, p);
  const double after = radial_rms(s, r);
  INFO("radial RMS " << before << " -> " << after);
  CHECK(after < 0.5 * before);  // measured: 0.36
  CHECK(mean_radius(s) == Approx(r).epsilon(0.005));
  // Plain Laplacian steps (mu = lambda would be no inflation) shrink; Taubin's pair
  // keeps the radius within half a percent where 20 lambda steps alone lose more.
  Mesh shrunk = m;
  for (int it = 0; it < 20; ++it) {
    std::vector<OpenMesh::Vec3d> q(shrunk.n_vertices());
    for (auto v : shrunk.vertices()) {
      OpenMesh::Vec3d c(0, 0, 0);
      int k = 0;
      for (auto w : shrunk.vv_range(v)) c += shrunk.point(w), ++k;
      q[v.idx()] = shrunk.point(v) + 0.5 * (c / k - shrunk.point(v));
    }
    for (auto v : shrunk.vertices()) shrunk.set_point(v, q[v.idx()]);
  }
  CHECK(std::fabs(mean_radius(shrunk) - r) > 2 * std::fabs(mean_radius(s) - r));
}

TEST_CASE("smoothing: boundary vertices stay put", "[smoothing]") {
  Mesh grid = pfc::make_grid(1.0, 20);
  pfc::jitter(grid, 0.3, 3);
  const Mesh s = pfc::taubin_smooth(grid, pfc::SmoothParams{});
  int boundary = 0, interior_moved = 0;
  for (auto v : grid.vertices()) {
    if (grid.is_boundary(v)) {
      ++boundary;
      CHECK(s.point(v) == grid.point(v));
    } else {
      interior_moved += s.point(v) != grid.point(v);
    }
  }
  CHECK(boundary > 0);
  CHECK(interior_moved > 0);
}

TEST_CASE("smoothing: the result is the same for any thread count", "[smoothing]") {
  // taubin_smooth gives a thread at least kVerticesPerThread vertices (as in
  // geometry/smooth.cpp): the mesh must be large enough that each count t
  // below really runs t threads, else every t is the one-thread case.
  constexpr std::size_t kVerticesPerThread = 4096;
  const Mesh m = noisy(pfc::make_creature(0, 6), 2);
  pfc::SmoothParams p;
  p.threads = 1;
  const Mesh one = pfc::taubin_smooth(m, p);
  for (int t : {2, 3, 8}) {
    INFO(t << " threads on " << m.n_vertices() << " vertices");
    REQUIRE(pfc::worker_threads(t, m.n_vertices() / kVerticesPerThread + 1) == t);
    p.threads = t;
    const Mesh many = pfc::taubin_smooth(m, p);
    int differ = 0;
    for (auto v : m.vertices()) differ += many.point(v) != one.point(v);
    CHECK(differ == 0);
  }
  // And the smoothing did something, so the comparison compares results.
  int moved = 0;
  for (auto v : m.vertices()) moved += one.point(v) != m.point(v);
  CHECK(moved > static_cast<int>(m.n_vertices()) / 2);
}

TEST_CASE("smoothing: the noise estimate separates clean shapes from noisy ones at every resolution", "[smoothing]") {
  const pfc::SmoothParams defaults;
  for (int sub : {3, 4, 5}) {
    for (const Mesh& clean : {pfc::make_icosphere(1.0, sub), pfc::make_creature(0, sub), pfc::make_creature(3, sub)}) {
      INFO("subdivisions " << sub << ", " << clean.n_vertices() << " vertices");
      const double n0 = pfc::estimate_noise(clean);
      const double n1 = pfc::estimate_noise(noisy(clean, 1));
      const double n3 = pfc::estimate_noise(noisy(clean, 3));
      INFO("clean " << n0 << ", noise 1 " << n1 << ", noise 3 " << n3);
      CHECK(n0 < 0.5 * defaults.min_noise);
      CHECK(n1 >= defaults.min_noise);
      CHECK(n3 > 2 * n1);
      CHECK_FALSE(pfc::should_smooth(defaults, n0));
      CHECK(pfc::should_smooth(defaults, n1));
      // Smoothing brings the estimate back under the threshold.
      CHECK(pfc::estimate_noise(pfc::taubin_smooth(noisy(clean, 3), defaults)) < defaults.min_noise);
    }
  }
  // The estimate is in mean edge lengths: scaling the mesh changes nothing.
  Mesh m = noisy(pfc::make_creature(1, 4), 2), big = m;
  for (auto v : big.vertices()) big.set_point(v, 250.0 * big.point(v));
  CHECK(pfc::estimate_noise(big) == Approx(pfc::estimate_noise(m)).epsilon(1e-9));
  pfc::SmoothParams never;
  never.iterations = 0;
  CHECK_FALSE(pfc::should_smooth(never, 1.0));
  pfc::SmoothParams always;
  always.min_noise = 0;
  CHECK(pfc::should_smooth(always, 0.0));
}

TEST_CASE("smoothing: degenerate meshes give an estimate of 0 and smooth without failing", "[smoothing]") {
  Mesh tri;
  auto a = tri.add_vertex({0, 0, 0}), b = tri.add_vertex({1, 0, 0}), c = tri.add_vertex({0, 1, 0});
  tri.add_face(a, b, c);
  CHECK(pfc::estimate_noise(tri) == 0.0);  // no interior vertex
  const Mesh s = pfc::taubin_smooth(tri, pfc::SmoothParams{});
  for (auto v : tri.vertices()) CHECK(s.point(v) == tri.point(v));
  CHECK(pfc::estimate_noise(Mesh()) == 0.0);
  CHECK(pfc::taubin_smooth(Mesh(), pfc::SmoothParams{}).n_vertices() == 0);
}

TEST_CASE("smoothing: spikes are moved back onto the surface, clean shapes have none", "[smoothing]") {
  const pfc::SmoothParams defaults;
  // (At 642 vertices, subdivision 3, one tip of the creature is sharp enough to count.)
  for (int sub : {4, 5})
    for (Mesh clean : {pfc::make_icosphere(1.0, sub), pfc::make_creature(0, sub), pfc::make_creature(2, sub)}) {
      INFO("subdivisions " << sub);
      const Mesh before = clean;
      CHECK(pfc::remove_spikes(clean, defaults) == 0);
      for (auto v : clean.vertices()) REQUIRE(clean.point(v) == before.point(v));
    }

  // Ten vertices far apart pushed 3 mean edge lengths out of an icosphere.
  const Mesh sphere = pfc::make_icosphere(1.0, 4);
  const double e = pfc::mean_edge_length(sphere);
  Mesh spiky = sphere;
  std::vector<int> ids;
  for (int k = 0; k < 10; ++k) ids.push_back(k * 250 + 7);
  for (int i : ids) {
    const auto v = spiky.vertex_handle(static_cast<unsigned>(i));
    spiky.set_point(v, spiky.point(v) * (1 + 3 * e));
  }
  Mesh fixed = spiky;
  CHECK(pfc::remove_spikes(fixed, defaults) == 10);
  for (auto v : fixed.vertices()) {
    const bool pushed = std::find(ids.begin(), ids.end(), v.idx()) != ids.end();
    if (pushed)
      CHECK(std::fabs(fixed.point(v).norm() - 1.0) < 0.1 * e);
    else
      CHECK(fixed.point(v) == spiky.point(v));
  }
  // Pushed inwards too; and spike = 0 keeps them.
  Mesh dent = sphere;
  const auto v0 = dent.vertex_handle(100);
  dent.set_point(v0, dent.point(v0) * (1 - 3 * e));
  CHECK(pfc::remove_spikes(dent, defaults) == 1);
  pfc::SmoothParams off;
  off.spike = 0;
  Mesh kept = spiky;
  CHECK(pfc::remove_spikes(kept, off) == 0);
  for (auto v : kept.vertices()) CHECK(kept.point(v) == spiky.point(v));
  // On a noisy surface the noise samples are not spikes, a real one still is.
  {
    Mesh rough = noisy(pfc::make_creature(0, 5), 3);
    const Mesh before = rough;
    CHECK(pfc::remove_spikes(rough, defaults) == 0);
    const auto v = rough.vertex_handle(4000);
    OpenMesh::Vec3d nrm(0, 0, 0);
    for (auto f : rough.vf_range(v)) nrm += rough.calc_face_normal(f);
    rough.set_point(v, rough.point(v) + 6 * pfc::mean_edge_length(before) * nrm.normalized());
    CHECK(pfc::remove_spikes(rough, defaults) == 1);
  }
  // A spike of under 1 mean edge length is not one.
  Mesh low = sphere;
  low.set_point(low.vertex_handle(7), low.point(low.vertex_handle(7)) * (1 + 0.5 * e));
  CHECK(pfc::remove_spikes(low, defaults) == 0);

}

TEST_CASE("smoothing: pfc-smooth copies a clean mesh byte for byte and smooths a noisy one", "[smoothing]") {
  using pfc_test::run;
  pfc_test::TempDir dir;
  const std::string tool = pfc_test::bin("smooth");
  const Mesh clean = pfc::make_creature(0, 4);
  pfc::write_mesh(dir.path + "/clean.off", clean);
  pfc::write_mesh(dir.path + "/noisy.off", noisy(clean, 3));
  pfc::write_mesh(dir.path + "/clean.ply", clean);

  pfc_test::RunResult r = run({tool, "clean.off", "-o", "c.off"}, dir.path);
  INFO("stderr: " << r.err);
  REQUIRE(r.code == 0);
  CHECK(r.err.find("unchanged") != std::string::npos);
  CHECK(pfc_test::slurp(dir.path + "/c.off") == pfc_test::slurp(dir.path + "/clean.off"));

  // Another output format: re-encoded, the same positions.
  r = run({tool, "-q", "clean.ply", "-o", "c2.off"}, dir.path);
  REQUIRE(r.code == 0);
  CHECK(r.err.empty());
  const Mesh c2 = pfc::read_mesh(dir.path + "/c2.off");
  const Mesh cp = pfc::read_mesh(dir.path + "/clean.ply");
  REQUIRE(c2.n_vertices() == cp.n_vertices());
  for (auto v : cp.vertices()) CHECK(c2.point(v) == cp.point(v));

  r = run({tool, "noisy.off", "-o", "n.off"}, dir.path);
  REQUIRE(r.code == 0);
  CHECK(r.err.find("10 lambda|mu iterations") != std::string::npos);
  const Mesh in = pfc::read_mesh(dir.path + "/noisy.off");
  const Mesh out = pfc::read_mesh(dir.path + "/n.off");
  const Mesh want = pfc::taubin_smooth(in, pfc::SmoothParams{});
  REQUIRE(out.n_vertices() == want.n_vertices());
  for (auto v : want.vertices()) CHECK((out.point(v) - want.point(v)).norm() == 0.0);

  // --min-noise 0 smooths the clean mesh too; --iterations 0 never smooths.
  REQUIRE(run({tool, "-q", "--min-noise", "0", "clean.off", "-o", "c3.off"}, dir.path).code == 0);
  CHECK(pfc_test::slurp(dir.path + "/c3.off") != pfc_test::slurp(dir.path + "/clean.off"));
  REQUIRE(run({tool, "-q", "--iterations", "0", "noisy.off", "-o", "n0.off"}, dir.path).code == 0);
  CHECK(pfc_test::slurp(dir.path + "/n0.off") == pfc_test::slurp(dir.path + "/noisy.off"));

  // Spikes: removed, so no byte copy; --spike 0 keeps them (a copy again).
  {
    Mesh spiky = clean;
    const double e = pfc::mean_edge_length(clean);
    for (int i : {10, 500, 1500}) {
      const auto v = spiky.vertex_handle(static_cast<unsigned>(i));
      OpenMesh::Vec3d n(0, 0, 0);
      for (auto f : spiky.vf_range(v)) n += spiky.calc_face_normal(f);
      spiky.set_point(v, spiky.point(v) + 4 * e * n.normalized());
    }
    pfc::write_mesh(dir.path + "/spiky.off", spiky);
    r = run({tool, "spiky.off", "-o", "s.off"}, dir.path);
    REQUIRE(r.code == 0);
    CHECK(r.err.find("3 spikes removed") != std::string::npos);
    CHECK(pfc_test::slurp(dir.path + "/s.off") != pfc_test::slurp(dir.path + "/spiky.off"));
    REQUIRE(run({tool, "-q", "--spike", "0", "spiky.off", "-o", "s0.off"}, dir.path).code == 0);
    CHECK(pfc_test::slurp(dir.path + "/s0.off") == pfc_test::slurp(dir.path + "/spiky.off"));
  }

  // --print-noise: the estimate on stdout, no mesh.
  r = run({tool, "--print-noise", "noisy.off"}, dir.path, 60, dir.path + "/noise.txt");
  REQUIRE(r.code == 0);
  const double printed = std::stod(pfc_test::slurp(dir.path + "/noise.txt"));
  CHECK(printed == Approx(pfc::estimate_noise(in)).margin(6e-5));

  // Refusals: one line, exit 1 (bad value) or 2 (usage), no output, no .tmp left.
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"--mu", "-0.2", "noisy.off", "-o", "bad.off"},
           {"noisy.off", "-o", "bad.xyz"},
           {"missing.off", "-o", "bad.off"},
           {"--min-noise", "-1", "noisy.off", "-o", "bad.off"},
           {"--spike-ratio", "0.5", "noisy.off", "-o", "bad.off"}}) {
    std::vector<std::string> argv{tool};
    argv.insert(argv.end(), args.begin(), args.end());
    r = run(argv, dir.path);
    INFO("args " << args[0] << " " << args[1] << "; stderr: " << r.err);
    CHECK(r.code == 1);
    const auto lines = pfc_test::lines_of(r.err);
    REQUIRE(lines.size() == 1);
    CHECK(lines[0].rfind("pfc-smooth: error: ", 0) == 0);
    CHECK_FALSE(std::filesystem::exists(dir.path + "/bad.off"));
    CHECK_FALSE(std::filesystem::exists(dir.path + "/bad.xyz"));
    CHECK_FALSE(pfc_test::tmp_left(dir.path));
  }
  r = run({tool, "--iterations", "-3", "noisy.off", "-o", "bad.off"}, dir.path);
  CHECK(r.code == 2);
  CHECK(pfc_test::lines_of(r.err).size() == 1);
  CHECK_FALSE(std::filesystem::exists(dir.path + "/bad.off"));
}

TEST_CASE("smoothing: TOSCA cat1 measures clean, its noisy copies noisy, and smoothing restores its geodesics",
          "[smoothing][tosca]") {
  const std::string path = pfc_test::data_path("tosca/cat1.off");
  if (!data_available(path)) return;
  const Mesh cat = pfc::read_mesh(path);
  const pfc::SmoothParams defaults;
  {
    Mesh copy = cat;
    CHECK(pfc::remove_spikes(copy, defaults) == 0);
  }
  // Outliers (pfc-degrade level 1): most are found and put back near their place.
  {
    pfc::DegradeParams p;
    p.type = pfc::DegradeType::Outliers;
    p.level = 1;
    const Mesh out = pfc::degrade(cat, p).mesh;
    std::vector<int> pushed;
    for (auto v : cat.vertices())
      if (out.point(v) != cat.point(v)) pushed.push_back(v.idx());
    REQUIRE(pushed.size() > 50);
    Mesh fixed = out;
    const int moved = pfc::remove_spikes(fixed, defaults);
    const double e = pfc::mean_edge_length(cat);
    int back = 0;
    for (int i : pushed) {
      const auto v = cat.vertex_handle(static_cast<unsigned>(i));
      back += (fixed.point(v) - cat.point(v)).norm() < 0.5 * e;
    }
    INFO(pushed.size() << " outliers, " << moved << " moves, " << back << " back within half an edge");
    CHECK(back >= 0.8 * pushed.size());
    CHECK(moved <= static_cast<int>(pushed.size()) + 5);
  }
  const double n0 = pfc::estimate_noise(cat);
  CHECK(n0 < 0.03);
  const Mesh n3 = noisy(cat, 3);
  CHECK(pfc::estimate_noise(noisy(cat, 1)) >= defaults.min_noise);
  CHECK(pfc::estimate_noise(n3) > 0.15);

  // Distances from two sources: noise lengthens them; smoothing brings the median ratio
  // to within 1 % (measured: 7 % longer before, 0.3 % after).
  const pfc::GeodesicSolver g_clean(cat), g_noisy(n3), g_smooth(pfc::taubin_smooth(n3, defaults));
  std::vector<double> before, after;
  for (int s : {0, 12000}) {
    const auto d0 = g_clean.distances({s}), d1 = g_noisy.distances({s}), d2 = g_smooth.distances({s});
    for (size_t i = 0; i < d0.size(); i += 5)
      if (d0[i] > 10) {
        before.push_back(d1[i] / d0[i]);
        after.push_back(d2[i] / d0[i]);
      }
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  INFO("median distance ratio noisy " << median(before) << ", smoothed " << median(after));
  CHECK(median(before) > 1.04);
  CHECK(std::fabs(median(after) - 1.0) < 0.01);
}
