// Curvature on shapes with known answers; errors as a fraction of max |K|.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "geometry/curvature.h"
#include "synthetic/shape.h"

namespace {

struct ErrorStats {
  double mean = 0, max = 0;
};

template <class Exact>
ErrorStats relative_errors(const pfc::Mesh& mesh, const std::vector<double>& k, Exact exact, double max_abs) {
  ErrorStats s;
  for (auto vh : mesh.vertices()) {
    double e = std::abs(k[vh.idx()] - exact(vh.idx())) / max_abs;
    s.mean += e;
    s.max = std::max(s.max, e);
  }
  s.mean /= mesh.n_vertices();
  return s;
}

double torus_k(double R, double r, int nv, int id) {
  double v = 2 * M_PI * (id % nv) / nv;
  return std::cos(v) / (r * (R + r * std::cos(v)));
}

}  // namespace

TEST_CASE("curvature: icosphere K = 1/r^2 within 1% at every vertex", "[curvature]") {
  const double r = 2.5;
  pfc::Mesh mesh = pfc::make_icosphere(r, 5);
  auto res = pfc::compute_curvature(mesh);
  auto s = relative_errors(mesh, res.gauss, [&](int) { return 1 / (r * r); }, 1 / (r * r));
  INFO("mean " << s.mean << " max " << s.max);
  CHECK(s.max <= 0.01);
}

TEST_CASE("curvature: torus K = cos v / (r (R + r cos v)) within 2% at every vertex", "[curvature]") {
  const double R = 2, r = 0.8;
  const int nu = 240, nv = 120;
  pfc::Mesh mesh = pfc::make_torus(R, r, nu, nv);
  // A thin tube: a ball of the default radius would be 0.2 r; the degree-4
  // jet keeps the fit exact to higher order there.
  pfc::CurvatureParams p;
  p.degree = 4;
  auto res = pfc::compute_curvature(mesh, p);
  const double max_abs = 1 / (r * (R - r));
  auto s = relative_errors(mesh, res.gauss, [&](int id) { return torus_k(R, r, nv, id); }, max_abs);
  INFO("mean " << s.mean << " max " << s.max);
  CHECK(s.max <= 0.02);
}

// Jitter of 10% of an edge length adds noise of relative size ~ (h/R)^2 / (rho/R)^3
// to a fit over a ball of radius rho on a mesh of edge h: these meshes and
// balls are chosen fine and wide enough for the bound (each ball holds about
// a thousand points); the estimator is the same.
TEST_CASE("curvature: jittered icosphere and torus, mean error <= 2%, max <= 5%", "[curvature][slow]") {
  SECTION("icosphere") {
    const double r = 1.0;
    pfc::Mesh mesh = pfc::make_icosphere(r, 6);
    pfc::jitter(mesh, 0.10, 7);
    pfc::CurvatureParams p;
    p.radius = 0.12;
    auto res = pfc::compute_curvature(mesh, p);
    auto s = relative_errors(mesh, res.gauss, [&](int) { return 1 / (r * r); }, 1 / (r * r));
    INFO("mean " << s.mean << " max " << s.max);
    CHECK(s.mean <= 0.02);
    CHECK(s.max <= 0.05);
  }
  SECTION("torus") {
    const double R = 3, r = 1.5;
    const int nu = 600, nv = 300;
    pfc::Mesh mesh = pfc::make_torus(R, r, nu, nv);
    pfc::jitter(mesh, 0.10, 11);
    pfc::CurvatureParams p;
    p.radius = 0.045;
    p.degree = 4;
    auto res = pfc::compute_curvature(mesh, p);
    const double max_abs = 1 / (r * (R - r));
    auto s = relative_errors(mesh, res.gauss, [&](int id) { return torus_k(R, r, nv, id); }, max_abs);
    INFO("mean " << s.mean << " max " << s.max);
    CHECK(s.mean <= 0.02);
    CHECK(s.max <= 0.05);
  }
}

TEST_CASE("curvature: an ellipsoid meshed at two resolutions gives the same field", "[curvature][slow]") {
  // Level-5 vertices (10,242) are the first vertices of level 7 (163,842):
  // compare there, default parameters. Tolerance: mean 1%, max 5% of max |K|
  // (measured: 0.52% and 4.6%; the coarse mesh has ~25 points per ball).
  pfc::Mesh coarse = pfc::make_ellipsoid(1.5, 1.0, 0.7, 5);
  pfc::Mesh fine = pfc::make_ellipsoid(1.5, 1.0, 0.7, 7);
  auto kc = pfc::compute_curvature(coarse).gauss;
  auto kf = pfc::compute_curvature(fine).gauss;
  double max_abs = 0;
  for (double k : kf) max_abs = std::max(max_abs, std::abs(k));
  double worst = 0, mean = 0;
  for (size_t i = 0; i < coarse.n_vertices(); ++i) {
    double e = std::abs(kc[i] - kf[i]) / max_abs;
    worst = std::max(worst, e);
    mean += e;
  }
  mean /= coarse.n_vertices();
  INFO("mean " << mean << " max " << worst << " (16x more vertices in the fine mesh)");
  CHECK(mean <= 0.01);
  CHECK(worst <= 0.05);
}

TEST_CASE("curvature: angle defect integrates to 2 pi chi (Gauss-Bonnet)", "[curvature]") {
  pfc::Mesh mesh = pfc::make_ellipsoid(1.5, 1.0, 0.7, 3);
  pfc::CurvatureParams p;
  p.method = pfc::CurvatureMethod::AngleDefect;
  auto res = pfc::compute_curvature(mesh, p);
  // Barycentric areas: sum K_i A_i = total angle defect = 4 pi exactly.
  std::vector<double> area(mesh.n_vertices(), 0.0);
  for (auto fh : mesh.faces()) {
    double a = mesh.calc_face_area(fh);
    for (auto vh : mesh.fv_range(fh)) area[vh.idx()] += a / 3;
  }
  double total = 0;
  for (size_t i = 0; i < area.size(); ++i) total += res.gauss[i] * area[i];
  CHECK(total == Approx(4 * M_PI).epsilon(1e-9));
}

TEST_CASE("curvature: scale-free: a scaled mesh gives K scaled by 1/s^2", "[curvature]") {
  pfc::Mesh a = pfc::make_creature(0, 4);
  pfc::Mesh b = a;
  for (auto vh : b.vertices()) b.point(vh) *= 37.0;
  auto ka = pfc::compute_curvature(a).gauss;
  auto kb = pfc::compute_curvature(b).gauss;
  for (size_t i = 0; i < ka.size(); i += 97) CHECK(kb[i] * 37.0 * 37.0 == Approx(ka[i]).margin(1e-9).epsilon(1e-6));
}

TEST_CASE("curvature: a dense mesh fitted through cluster centroids matches the analytic field and the direct fit",
          "[curvature][slow]") {
  // Level 7 (163,842 vertices) with a ball of 0.03 sqrt(area): about 500
  // vertices per ball, so the fit goes through cluster centroids. Measured
  // against the ellipsoid's K: clustered mean 0.21 %, max 2.1 % of max |K|;
  // direct (every vertex of the ball) mean 0.18 %, max 1.6 %.
  const double a = 1.5, b = 1.0, c = 0.7;
  const pfc::Mesh mesh = pfc::make_ellipsoid(a, b, c, 7);
  auto exact = [&](int id) {
    const auto p = mesh.point(pfc::Mesh::VertexHandle(id));
    const double q = p[0] * p[0] / (a * a * a * a) + p[1] * p[1] / (b * b * b * b) + p[2] * p[2] / (c * c * c * c);
    return 1.0 / (a * a * b * b * c * c * q * q);
  };
  double max_abs = 0;
  for (auto vh : mesh.vertices()) max_abs = std::max(max_abs, std::abs(exact(vh.idx())));
  pfc::CurvatureParams p;
  p.radius = 0.03;  // about 500 vertices per ball: beyond max_ball_points (240)
  const pfc::CurvatureResult clustered = pfc::compute_curvature(mesh, p);
  REQUIRE(clustered.clustered);
  const ErrorStats s = relative_errors(mesh, clustered.gauss, exact, max_abs);
  INFO("clustered: mean " << s.mean << " max " << s.max);
  CHECK(s.mean <= 0.005);
  CHECK(s.max <= 0.03);
  p.max_ball_points = 0;
  const pfc::CurvatureResult direct = pfc::compute_curvature(mesh, p);
  REQUIRE(!direct.clustered);
  const ErrorStats d = relative_errors(mesh, direct.gauss, exact, max_abs);
  INFO("direct: mean " << d.mean << " max " << d.max);
  CHECK(d.mean <= 0.005);
  // The thread count does not change a bit.
  pfc::CurvatureParams one;
  one.radius = p.radius;
  one.threads = 1;
  CHECK(pfc::compute_curvature(mesh, one).gauss == clustered.gauss);
}
