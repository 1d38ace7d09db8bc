// Tests of dense/functional_map.h's closest_on_triangle: the nearest point of
// a triangle in R^d in its three forms (double, float, dot products only)
// against a brute-force search over the triangle, every Voronoi region of
// the triangle included.
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "dense/functional_map.h"

namespace {

double dist2_at(const std::vector<double>& q, const std::vector<std::vector<double>>& p, double u, double v) {
  double s = 0;
  for (size_t k = 0; k < q.size(); ++k) {
    const double x = (1 - u - v) * p[0][k] + u * p[1][k] + v * p[2][k] - q[k];
    s += x * x;
  }
  return s;
}

// The least squared distance over a fine grid of the triangle's barycentrics.
double brute_force(const std::vector<double>& q, const std::vector<std::vector<double>>& p) {
  double best = std::numeric_limits<double>::infinity();
  const int n = 400;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) best = std::min(best, dist2_at(q, p, i / double(n), j / double(n)));
  return best;
}

}  // namespace

TEST_CASE("closest_on_triangle: the three forms agree with a brute-force search, in any region", "[dense]") {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0, 1);
  for (int trial = 0; trial < 60; ++trial) {
    const int d = 2 + trial % 7;  // 2 .. 8 dimensions
    std::vector<std::vector<double>> p(3, std::vector<double>(static_cast<size_t>(d)));
    std::vector<double> q(static_cast<size_t>(d));
    for (auto& row : p)
      for (double& x : row) x = normal(rng);
    // Queries near, inside and far from the triangle, so every region (corners, edges, face) occurs.
    const double spread = 0.3 + 1.5 * (trial % 4);
    for (size_t k = 0; k < q.size(); ++k) q[k] = (p[0][k] + p[1][k] + p[2][k]) / 3 + spread * normal(rng);
    const double want = brute_force(q, p);

    const pfc::TrianglePoint t = pfc::closest_on_triangle(q.data(), p[0].data(), p[1].data(), p[2].data(), d);
    INFO("trial " << trial << ", dimension " << d);
    CHECK(t.bary[0] + t.bary[1] + t.bary[2] == Approx(1));
    for (double b : t.bary) CHECK(b >= -1e-12);
    CHECK(t.dist2 <= want + 1e-12);  // the exact minimum is no larger than the grid's
    CHECK(t.dist2 == Approx(want).epsilon(1e-3).margin(1e-4));
    CHECK(t.dist2 == Approx(dist2_at(q, p, t.bary[1], t.bary[2])).margin(1e-12));

    std::vector<float> qf(q.begin(), q.end());
    std::vector<std::vector<float>> pf;
    for (const auto& row : p) pf.emplace_back(row.begin(), row.end());
    const pfc::TrianglePoint tf = pfc::closest_on_triangle(qf.data(), pf[0].data(), pf[1].data(), pf[2].data(), d);
    for (int k = 0; k < 3; ++k) CHECK(tf.bary[static_cast<size_t>(k)] == Approx(t.bary[static_cast<size_t>(k)]).margin(1e-4));

    std::array<double, 3> qp{};
    std::array<std::array<double, 3>, 3> pp{};
    double qq = 0;
    for (size_t k = 0; k < q.size(); ++k) qq += q[k] * q[k];
    for (size_t a = 0; a < 3; ++a) {
      for (size_t k = 0; k < q.size(); ++k) qp[a] += q[k] * p[a][k];
      for (size_t b = 0; b < 3; ++b)
        for (size_t k = 0; k < q.size(); ++k) pp[a][b] += p[a][k] * p[b][k];
    }
    const pfc::TrianglePoint tg = pfc::closest_on_triangle(qp, pp, qq);
    for (int k = 0; k < 3; ++k) CHECK(tg.bary[static_cast<size_t>(k)] == Approx(t.bary[static_cast<size_t>(k)]).margin(1e-9));
    CHECK(tg.dist2 == Approx(t.dist2).margin(1e-9));
  }
}

TEST_CASE("closest_on_triangle: a degenerate triangle gives its first corner's region or a point on it", "[dense]") {
  // All three corners on one line: the nearest point still lies on the segment.
  const double p0[2] = {0, 0}, p1[2] = {1, 0}, p2[2] = {2, 0}, q[2] = {1.5, 1};
  const pfc::TrianglePoint t = pfc::closest_on_triangle(q, p0, p1, p2, 2);
  CHECK(t.bary[0] + t.bary[1] + t.bary[2] == Approx(1));
  CHECK(t.dist2 == Approx(1).margin(1e-9));
}
