#pragma once
// The Laplace-Beltrami operator of a triangle mesh and its smallest
// eigenpairs: the basis the functional map (dense/functional_map.h) lives in.
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "core/mesh.h"

namespace pfc {

// The cotangent stiffness matrix W (#V x #V, symmetric positive semi-definite,
// W_ij = -(cot a_ij + cot b_ij) / 2 off the diagonal, rows summing to 0) and
// the lumped mass (#V values, a third of the area of the faces around each
// vertex), both for the mesh scaled by `scale` (positions times scale; 1 = as is).
// Cotangents are clamped to [-1e4, 1e4] so that a degenerate face cannot make
// the matrix singular beyond its constant null space.
struct Laplacian {
  Eigen::SparseMatrix<double> stiffness;  // W, #V x #V
  Eigen::VectorXd mass;                   // #V values, area units (of the scaled mesh)
};
Laplacian cotangent_laplacian(const Mesh& mesh, double scale = 1);

// The lumped mass alone: a third of the area of the faces around each vertex
// (#V values), positions times `scale`.
Eigen::VectorXd lumped_mass(const std::vector<Mesh::Point>& points, const std::vector<Triangle>& tris,
                            double scale = 1);

struct EigenbasisParams {
  int k = 100;              // eigenpairs wanted (the smallest)
  double shift = -1;        // sigma of the shift-invert in units of 4 pi / area (Weyl's law: the mean
                            // spacing of the eigenvalues); below 0, W - sigma M is positive definite
  double tolerance = 1e-5;  // relative accuracy of the Lanczos iteration (Spectra; single precision:
                            // its residuals reach about 1e-6, so not much below 1e-5)
  int max_iterations = 1000;
};

// The k smallest solutions of W phi = lambda M phi, lambda increasing, the
// eigenvectors M-orthonormal (Phi^T M Phi = I). None is missed: the count of
// eigenvalues below the k-th (Sylvester's inertia of one more factorisation)
// is checked, and eigenpairs Lanczos missed (copies of an exactly repeated
// eigenvalue, on symmetric meshes) are found on the deflated operator. Throws
// pfc::Error when the solver does not converge, when eigenpairs are still
// missing after three deflated runs, or when the mesh has fewer than k + 2
// vertices.
struct Eigenbasis {
  Eigen::VectorXd values;   // k eigenvalues, increasing (the first ~0)
  Eigen::MatrixXd vectors;  // #V x k
  Eigen::VectorXd mass;     // #V lumped masses
  int iterations = 0;       // Lanczos restarts used (all runs)
  int recovered = 0;        // eigenpairs the first Lanczos run missed and the deflated run found
};
Eigenbasis laplacian_eigenbasis(const Laplacian& laplacian, const EigenbasisParams& params = {});

}  // namespace pfc
