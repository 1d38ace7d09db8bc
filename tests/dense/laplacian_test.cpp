// Tests of common/dense/laplacian.h on analytic shapes: the unit sphere's
// Laplace-Beltrami spectrum l (l + 1) with multiplicities 1, 3, 5, 7, the
// eigenvectors M-orthonormal, the stiffness rows summing to 0 and the mass to
// the area; the unit-area scaling; the refusal of too small a mesh.
#include <cmath>

#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>

#include "core/error.h"
#include "dense/laplacian.h"
#include "geometry/curvature.h"
#include "synthetic/shape.h"
#include "test_support.h"

TEST_CASE("laplacian: unit sphere spectrum l(l+1) with multiplicities 2l+1", "[dense][laplacian]") {
  const pfc::Mesh sphere = pfc::make_icosphere(1.0, 3);  // 642 vertices
  const pfc::Laplacian lap = pfc::cotangent_laplacian(sphere);
  CHECK(lap.mass.sum() == Approx(pfc::surface_area(sphere)).epsilon(1e-12));
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(lap.mass.size());
  CHECK((lap.stiffness * ones).cwiseAbs().maxCoeff() < 1e-9);
  pfc::EigenbasisParams params;
  // Exactly the groups l = 0..3: the last, 7-fold (on the icosphere it splits
  // 4 + 3, each exactly repeated), must come out whole.
  params.k = 16;
  const pfc::Eigenbasis basis = pfc::laplacian_eigenbasis(lap, params);
  REQUIRE(basis.values.size() == 16);
  CHECK(std::abs(basis.values[0]) < 1e-6);
  for (int i = 1; i <= 3; ++i) CHECK(basis.values[i] == Approx(2).epsilon(0.02));
  for (int i = 4; i <= 8; ++i) CHECK(basis.values[i] == Approx(6).epsilon(0.02));
  for (int i = 9; i <= 15; ++i) CHECK(basis.values[i] == Approx(12).epsilon(0.03));
  for (int i = 1; i < 16; ++i) CHECK(basis.values[i] >= basis.values[i - 1]);
  // M-orthonormal to the Lanczos vectors' single precision: unit norms to
  // rounding, the products of different vectors within 1e-5 (7e-7 here;
  // 6e-5 with the shift at -1e-3 instead of one eigenvalue spacing, dense/laplacian.cpp).
  const Eigen::MatrixXd gram = basis.vectors.transpose() * lap.mass.asDiagonal() * basis.vectors;
  CHECK((gram.diagonal() - Eigen::VectorXd::Ones(16)).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((gram - Eigen::MatrixXd::Identity(16, 16)).cwiseAbs().maxCoeff() < 1e-5);
}

namespace {
// Two copies of a mesh, at the same place, sharing no vertex: a Laplacian
// that is two equal blocks, every eigenvalue exactly twice.
pfc::Mesh twice(const pfc::Mesh& m) {
  pfc::Mesh out;
  for (int copy = 0; copy < 2; ++copy) {
    const int base = static_cast<int>(out.n_vertices());
    for (const auto v : m.vertices()) out.add_vertex(m.point(v));
    for (const auto f : m.faces()) {
      std::vector<pfc::Mesh::VertexHandle> vs;
      for (const auto v : m.fv_range(f)) vs.push_back(pfc::Mesh::VertexHandle(base + v.idx()));
      out.add_face(vs);
    }
  }
  return out;
}
}  // namespace

TEST_CASE("laplacian: no copy of a repeated eigenvalue is missed", "[dense][laplacian]") {
  // From one start vector a Krylov space holds one direction of each
  // eigenspace; on the icospheres (repeated eigenvalues by symmetry) and on
  // two equal blocks (every eigenvalue twice) Lanczos alone misses 1 to 4
  // copies in 6 of these 17 cases. The k smallest must match a dense
  // solver's, and the vectors stay M-orthonormal.
  for (int sub = 1; sub <= 2; ++sub)
    for (int copies = 1; copies <= 2; ++copies)
      for (int k : {4, 8, 16, 25, 40}) {
        const pfc::Mesh one = pfc::make_icosphere(1.0, sub);
        const pfc::Mesh m = copies == 2 ? twice(one) : one;
        if (static_cast<int>(m.n_vertices()) < k + 30) continue;
        const pfc::Laplacian lap = pfc::cotangent_laplacian(m);
        pfc::EigenbasisParams params;
        params.k = k;
        const pfc::Eigenbasis basis = pfc::laplacian_eigenbasis(lap, params);
        const Eigen::VectorXd inv_sqrt = lap.mass.cwiseSqrt().cwiseInverse();
        const Eigen::MatrixXd s = inv_sqrt.asDiagonal() * Eigen::MatrixXd(lap.stiffness) * inv_sqrt.asDiagonal();
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> dense(s);
        INFO("subdivisions " << sub << ", copies " << copies << ", k " << k << ", recovered " << basis.recovered);
        REQUIRE(basis.values.size() == k);
        CHECK((basis.values - dense.eigenvalues().head(k)).cwiseAbs().maxCoeff() < 1e-6);
        const Eigen::MatrixXd gram = basis.vectors.transpose() * basis.mass.asDiagonal() * basis.vectors;
        CHECK((gram - Eigen::MatrixXd::Identity(k, k)).cwiseAbs().maxCoeff() < 1e-5);
      }
}

TEST_CASE("laplacian: a group the k-th eigenvalue splits is no missing eigenpair", "[dense][laplacian]") {
  // The 12-vertex icosahedron: 0, then 2 three times, then 4.34 five
  // times. Any k from 5 to 8 cuts that group; the k smallest are then 0,
  // 2, 2, 2 and k - 4 copies of 4.34, found without an error.
  const pfc::Laplacian lap = pfc::cotangent_laplacian(pfc::make_icosphere(1.0, 0));
  for (int k = 5; k <= 9; ++k) {
    pfc::EigenbasisParams params;
    params.k = k;
    const pfc::Eigenbasis basis = pfc::laplacian_eigenbasis(lap, params);
    INFO("k " << k);
    REQUIRE(basis.values.size() == k);
    CHECK(std::abs(basis.values[0]) < 1e-9);
    for (int i = 1; i <= 3; ++i) CHECK(basis.values[i] == Approx(basis.values[1]).epsilon(1e-9));
    for (int i = 4; i < k; ++i) CHECK(basis.values[i] == Approx(basis.values[4]).epsilon(1e-9));
    CHECK(basis.values[4] > basis.values[3] * 1.5);
  }
}

TEST_CASE("laplacian: scaling to unit area scales the eigenvalues by the area", "[dense][laplacian]") {
  const pfc::Mesh sphere = pfc::make_icosphere(2.0, 2);
  const double area = pfc::surface_area(sphere);
  pfc::EigenbasisParams params;
  params.k = 4;
  const pfc::Eigenbasis raw = pfc::laplacian_eigenbasis(pfc::cotangent_laplacian(sphere), params);
  const pfc::Eigenbasis unit = pfc::laplacian_eigenbasis(pfc::cotangent_laplacian(sphere, 1 / std::sqrt(area)), params);
  CHECK(raw.values[1] == Approx(0.5).epsilon(0.03));  // 2 / r^2
  CHECK(unit.values[1] == Approx(raw.values[1] * area).epsilon(1e-6));
}

TEST_CASE("laplacian: too few vertices for k eigenpairs", "[dense][laplacian]") {
  const pfc::Mesh sphere = pfc::make_icosphere(1.0, 0);  // 12 vertices
  pfc::EigenbasisParams params;
  params.k = 20;
  CHECK(pfc_test::error_of([&] { pfc::laplacian_eigenbasis(pfc::cotangent_laplacian(sphere), params); })
            .find("need at least 22 vertices") != std::string::npos);
}
