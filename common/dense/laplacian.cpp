#include "dense/laplacian.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/SparseCholesky>
#include <Spectra/SymEigsShiftSolver.h>

#include "core/error.h"

namespace pfc {
namespace {

// (S - sigma I)^-1 x for S = M^-1/2 W M^-1/2 by a sparse LDLT: the operation
// Spectra's shift-invert solver needs (its own wrappers factor with LU).
class ShiftInvertLdlt {
 public:
  using Scalar = double;
  explicit ShiftInvertLdlt(const Eigen::SparseMatrix<double>& s) : s_(s) {}
  Eigen::Index rows() const { return s_.rows(); }
  Eigen::Index cols() const { return s_.cols(); }
  void set_shift(const double& sigma) {
    Eigen::SparseMatrix<double> id(s_.rows(), s_.cols());
    id.setIdentity();
    ldlt_.compute(s_ - sigma * id);
    if (ldlt_.info() != Eigen::Success) throw Error("eigenbasis: cannot factor the shifted Laplacian");
  }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, s_.rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, s_.rows());
    y = ldlt_.solve(x);
  }

 private:
  const Eigen::SparseMatrix<double>& s_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
};

double clamp_cot(double c) { return std::max(-1e4, std::min(1e4, c)); }

}  // namespace

Eigen::VectorXd lumped_mass(const std::vector<Mesh::Point>& p, const std::vector<Triangle>& tris, double scale) {
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(p.size()));
  const double s2 = scale * scale;
  for (const Triangle& f : tris) {
    const double area = 0.5 * OpenMesh::cross(p[f[1]] - p[f[0]], p[f[2]] - p[f[0]]).norm() * s2;
    for (int k = 0; k < 3; ++k) mass[f[k]] += area / 3;
  }
  return mass;
}

Laplacian cotangent_laplacian(const Mesh& mesh, double scale) {
  const int n = static_cast<int>(mesh.n_vertices());
  const std::vector<Mesh::Point> p = mesh_points(mesh);
  const std::vector<Triangle> tris = mesh_triangles(mesh, "laplacian");
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(tris.size() * 12);
  Laplacian lap;
  lap.mass = lumped_mass(p, tris, scale);
  for (const Triangle& f : tris) {
    for (int k = 0; k < 3; ++k) {
      const int i = f[k], j = f[(k + 1) % 3], o = f[(k + 2) % 3];  // edge (i, j) opposite o
      const Mesh::Point u = p[i] - p[o], v = p[j] - p[o];
      const double cross = OpenMesh::cross(u, v).norm();
      const double cot = clamp_cot(cross > 0 ? OpenMesh::dot(u, v) / cross : 1e4);
      const double w = 0.5 * cot;
      t.emplace_back(i, j, -w);
      t.emplace_back(j, i, -w);
      t.emplace_back(i, i, w);
      t.emplace_back(j, j, w);
    }
  }
  lap.stiffness.resize(n, n);
  lap.stiffness.setFromTriplets(t.begin(), t.end());  // cotangents are scale-free
  return lap;
}

Eigenbasis laplacian_eigenbasis(const Laplacian& lap, const EigenbasisParams& params) {
  const int n = static_cast<int>(lap.mass.size());
  if (params.k < 1 || n < params.k + 2)
    throw Error("eigenbasis: " + std::to_string(params.k) + " eigenpairs need at least " +
                std::to_string(params.k + 2) + " vertices (the mesh has " + std::to_string(n) + ")");
  for (int i = 0; i < n; ++i)
    if (!(lap.mass[i] > 0)) throw Error("eigenbasis: vertex " + std::to_string(i) + " has no area (unused or degenerate)");
  const Eigen::VectorXd inv_sqrt = lap.mass.cwiseSqrt().cwiseInverse();
  const Eigen::SparseMatrix<double> s = inv_sqrt.asDiagonal() * lap.stiffness * inv_sqrt.asDiagonal();
  ShiftInvertLdlt op(s);
  const int ncv = std::min(n, std::max(2 * params.k + 1, params.k + 20));
  Spectra::SymEigsShiftSolver<ShiftInvertLdlt> eigs(op, params.k, ncv, params.shift);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, params.max_iterations, params.tolerance,
               Spectra::SortRule::SmallestAlge);
  if (eigs.info() != Spectra::CompInfo::Successful)
    throw Error("eigenbasis: the Laplace-Beltrami eigensolver did not converge (" + std::to_string(params.k) +
                " eigenpairs)");
  Eigenbasis basis;
  basis.values = eigs.eigenvalues();
  basis.vectors = inv_sqrt.asDiagonal() * eigs.eigenvectors();
  basis.mass = lap.mass;
  basis.iterations = static_cast<int>(eigs.num_iterations());
  // Sign convention (deterministic output): each eigenvector's largest |entry| positive.
  for (int j = 0; j < basis.vectors.cols(); ++j) {
    Eigen::Index at = 0;
    basis.vectors.col(j).cwiseAbs().maxCoeff(&at);
    if (basis.vectors(at, j) < 0) basis.vectors.col(j) *= -1;
  }
  return basis;
}

}  // namespace pfc
