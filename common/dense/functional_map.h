#pragma once
// Functional maps between two meshes' Laplace-Beltrami bases
// (dense/laplacian.h): the fit to corresponding functions with the
// commutativity term, ZoomOut (spectral upsampling, Melzi et al. 2019), and
// the pointwise map a functional map stands for.
//
// Convention: for a pointwise map T: A -> B, the functional map C (kA x kB)
// takes the coefficients of a function f on B to those of f o T on A:
// Phi_A C ~ Pi Phi_B (Pi: #V(A) x #V(B), Pi(i, T(i)) = 1), so T(i) is the row
// of Phi_B nearest to row i of Phi_A C.
#include <array>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/mesh.h"

namespace pfc {

// The C (k x k, k = rows of the coefficients) minimising
//   ||C coef_b - coef_a||^2 + mu sum_ij (lambda_a_i - lambda_b_j)^2 C_ij^2
// for coef_a, coef_b: k x D coefficients of D corresponding functions on A
// and B (Phi^T M f), lambda the first k eigenvalues (any common unit);
// `residual` (unless null) receives ||C coef_b - coef_a|| / ||coef_a||.
Eigen::MatrixXd fit_functional_map(const Eigen::MatrixXd& coef_a, const Eigen::MatrixXd& coef_b,
                                   const Eigen::VectorXd& lambda_a, const Eigen::VectorXd& lambda_b, double mu,
                                   double* residual);

// Nearest rows (Euclidean) of a point set in R^d, a kd-tree (nanoflann).
class RowIndex {
 public:
  // The first `dims` columns of `points` (n x >= dims), copied.
  RowIndex(const Eigen::MatrixXd& points, int dims);
  ~RowIndex();
  RowIndex(RowIndex&&) noexcept;
  // The row nearest to `query` (`dims` values); `dist2` (unless null) its squared distance.
  int nearest(const double* query, double* dist2 = nullptr) const;
  int dims() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// For each row of `queries` (n x d) the nearest row of `points` (m x d),
// by brute force in blocks (matrix products); `dist2` (unless null) receives
// the squared distances. Ties go to the lower row.
std::vector<int> nearest_rows(const Eigen::MatrixXd& queries, const Eigen::MatrixXd& points,
                              std::vector<double>* dist2 = nullptr);

// Capacities for a one-to-one assignment by area: for each vertex j of the
// target, its area in units of the source's mean vertex area (both meshes
// scaled to the same total), rounded, at least 1. Equal, even meshings give 1
// everywhere; a target vertex twice the source's mean area takes 2.
std::vector<int> area_capacity(const Eigen::VectorXd& target_area, const Eigen::VectorXd& source_area);

struct ZoomOutParams {
  int k_start = 20;  // size of the initial functional map
  int k_end = 100;   // size of the final one
  int step = 5;      // basis functions added per iteration
  bool one_to_one = false;  // bijective ZoomOut: each step's maps made one-to-one by area locally (a sparse auction)
};

// One ZoomOut iteration: the map at size k and its energy.
struct ZoomOutStep {
  int k = 0;              // basis size of the step
  double energy = 0;      // mean over A's vertices of the squared distance to the image's embedding (unit-area basis)
};

struct ZoomOutResult {
  Eigen::MatrixXd c;               // k_end x k_end: the final functional map
  std::vector<int> image;          // #V(A): the final pointwise map, 0-based vertex ids of B
  std::vector<ZoomOutStep> steps;  // per iteration, k increasing
};

// ZoomOut from the pointwise map `image0` (#V(A) vertex ids of B): at each
// size k, C = Phi_a[:, :k]^T M_a Phi_b[image, :k], then every vertex i of A
// to the vertex of B nearest to row i of Phi_a C in the embedding Phi_b[:, :k].
// The nearest vertex is searched locally (the global search of ZoomOut costs
// #V(A) #V(B) k per step): from the best of i's current image and its
// neighbours' images, descending over B's edges while the distance drops.
// phi_a, phi_b: #V x >= k_end, M-orthonormal; mass_a: #V(A);
// neighbours_b: B's vertex adjacency; neighbours_a: A's.
// With `guide_weight` > 0 the distance searched adds guide_weight times the
// squared distance between rows of guide_a (#V(A) x D) and guide_b (#V(B) x
// D), corresponding functions (the landmark functions) that keep the map on
// the landmarks' side.
ZoomOutResult zoomout(const Eigen::MatrixXd& phi_a, const Eigen::VectorXd& mass_a, const Eigen::MatrixXd& phi_b,
                      const std::vector<std::vector<int>>& neighbours_a,
                      const std::vector<std::vector<int>>& neighbours_b, const std::vector<int>& image0,
                      const ZoomOutParams& params, const Eigen::MatrixXd* guide_a = nullptr,
                      const Eigen::MatrixXd* guide_b = nullptr, double guide_weight = 0);

// One mesh of a bijective ZoomOut: its basis (#V x >= k_end, M-orthonormal),
// lumped mass, vertex adjacency and, optionally, guide functions (#V x D).
struct ZoomOutSide {
  const Eigen::MatrixXd* phi = nullptr;
  const Eigen::VectorXd* mass = nullptr;
  const std::vector<std::vector<int>>* neighbours = nullptr;
  const Eigen::MatrixXd* guide = nullptr;
};

// ZoomOut of both directions together, each map kept near the inverse of the
// other (the bijectivity term of Ren et al. 2021, "Discrete optimization for
// shape matching"): at each size k, C_ab and C_ba from the current maps, then
// every vertex i of A to the vertex j of B minimising
//   |Phi_a(i) C_ab - Phi_b(j)|^2 + |Phi_a(i) - Phi_b(j) C_ba|^2
// (+ the guide term as in zoomout), and B to A the same way. Searched
// locally as zoomout. Returns {A -> B, B -> A}; `threads` (1 or 2) runs the
// two searches of a step side by side, the result does not depend on it.
std::array<ZoomOutResult, 2> zoomout_bijective(const ZoomOutSide& a, const ZoomOutSide& b,
                                               const std::vector<int>& image_ab0, const std::vector<int>& image_ba0,
                                               const ZoomOutParams& params, double guide_weight, int threads);

// A point of a triangle: its barycentric coordinates.
struct TrianglePoint {
  std::array<double, 3> bary{};  // w.r.t. the triangle's corners in order, sum 1, each in [0, 1]
  double dist2 = 0;              // squared distance from the query
};

// The point of triangle (p0, p1, p2) nearest to q, all in R^d (d values each).
TrianglePoint closest_on_triangle(const double* q, const double* p0, const double* p1, const double* p2, int d);
// The same for points in single precision (the sums in double).
TrianglePoint closest_on_triangle(const float* q, const float* p0, const float* p1, const float* p2, int d);
// The same from dot products only: qp[k] = q.p_k, pp[k][l] = p_k.p_l, qq = q.q
// (for queries that are combinations of a few fixed points, whose products
// are computed once).
TrianglePoint closest_on_triangle(const std::array<double, 3>& qp, const std::array<std::array<double, 3>, 3>& pp,
                                  double qq);

}  // namespace pfc
