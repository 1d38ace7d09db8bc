#include "dense/laplacian.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include <Eigen/SparseCholesky>
#include <Spectra/SymEigsShiftSolver.h>

#include "core/error.h"

namespace pfc {
namespace {

// (S - sigma I)^-1 x for S = M^-1/2 W M^-1/2 by a sparse LDLT: the operation
// Spectra's shift-invert solver needs (its own wrappers factor with LU).
// The factor and the solve are in double; the Lanczos vectors Spectra keeps
// are single precision (Scalar = float). Their full reorthogonalisation,
// 2k + 1 vectors of #V values read at every Lanczos step, is most of the
// solver's time and is bound by memory traffic, which single precision
// halves: 200 eigenpairs of a 5,000-vertex Laplacian in 0.39 s instead of
// 0.60 s.
class ShiftInvertLdlt {
 public:
  using Scalar = float;
  explicit ShiftInvertLdlt(const Eigen::SparseMatrix<double>& s) : s_(s), x_(s.rows()) {}
  Eigen::Index rows() const { return s_.rows(); }
  Eigen::Index cols() const { return s_.cols(); }
  void set_shift(const float& sigma) {
    if (factored_ && sigma == shift_) return;  // a second run at the same shift reuses the factor
    Eigen::SparseMatrix<double> id(s_.rows(), s_.cols());
    id.setIdentity();
    ldlt_.compute(s_ - static_cast<double>(sigma) * id);
    if (ldlt_.info() != Eigen::Success) throw Error("eigenbasis: cannot factor the shifted Laplacian");
    factored_ = true;
    shift_ = sigma;
  }
  void perform_op(const float* x_in, float* y_out) const {
    x_ = Eigen::Map<const Eigen::VectorXf>(x_in, s_.rows()).cast<double>();
    Eigen::Map<Eigen::VectorXf>(y_out, s_.rows()) = ldlt_.solve(x_).cast<float>();
  }

 private:
  const Eigen::SparseMatrix<double>& s_;
  mutable Eigen::VectorXd x_;  // the input in double (Spectra calls perform_op from one thread)
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
  bool factored_ = false;
  float shift_ = 0;
};

// The same operation restricted to the complement of the columns of q
// (orthonormal, in the space of S): (I - Q Q^T) (S - sigma I)^-1 (I - Q Q^T).
// Its largest eigenvalues are 1 / (lambda - sigma) for the eigenpairs not
// in Q, so a second Lanczos run on it finds the eigenpairs the first one missed.
class DeflatedShiftInvert {
 public:
  using Scalar = float;
  DeflatedShiftInvert(ShiftInvertLdlt& inner, const Eigen::MatrixXd& q) : inner_(inner), q_(q), x_(inner.rows()) {}
  Eigen::Index rows() const { return inner_.rows(); }
  Eigen::Index cols() const { return inner_.cols(); }
  void set_shift(const float& sigma) { inner_.set_shift(sigma); }
  void perform_op(const float* x_in, float* y_out) const {
    const Eigen::Index n = inner_.rows();
    x_ = Eigen::Map<const Eigen::VectorXf>(x_in, n).cast<double>();
    x_ -= q_ * (q_.transpose() * x_);
    Eigen::VectorXf xf = x_.cast<float>();
    inner_.perform_op(xf.data(), y_out);
    Eigen::Map<Eigen::VectorXf> y(y_out, n);
    x_ = y.cast<double>();
    x_ -= q_ * (q_.transpose() * x_);
    y = x_.cast<float>();
  }

 private:
  ShiftInvertLdlt& inner_;  // already factored at the shift: set_shift reuses it
  const Eigen::MatrixXd& q_;
  mutable Eigen::VectorXd x_;
};

// The number of eigenvalues of the symmetric s below tau: the negative pivots
// of an LDL^T factor of s - tau I (Sylvester's law of inertia; the fill-reducing
// permutation is a congruence, so it keeps the count). A zero pivot, tau on an
// eigenvalue to rounding, moves tau down by a millionth of `unit` and tries
// again; tau is left at the value counted below.
int eigenvalues_below(const Eigen::SparseMatrix<double>& s, double& tau, double unit) {
  Eigen::SparseMatrix<double> id(s.rows(), s.cols());
  id.setIdentity();
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  ldlt.analyzePattern(s);
  for (int attempt = 0; attempt < 4; ++attempt, tau -= 1e-6 * unit) {
    ldlt.factorize(s - tau * id);
    if (ldlt.info() != Eigen::Success) continue;
    const Eigen::VectorXd d = ldlt.vectorD();
    if (!d.allFinite() || (d.array() == 0).any()) continue;
    return static_cast<int>((d.array() < 0).count());
  }
  throw Error("eigenbasis: cannot factor the Laplacian shifted to its k-th eigenvalue");
}

// One Lanczos run on op for nev eigenpairs: the Ritz vectors, normalised, in
// double, and the restarts it took; an error when it does not converge.
// dim is the dimension of the space op acts on (#V, less the deflated vectors).
struct Ritz {
  Eigen::MatrixXd vectors;
  int iterations = 0;
};
template <class Op>
Ritz lanczos(Op& op, int nev, int dim, double sigma, const EigenbasisParams& params) {
  const int ncv = std::min(dim, std::max(2 * nev + 1, nev + 20));
  Spectra::SymEigsShiftSolver<Op> eigs(op, nev, ncv, static_cast<float>(sigma));
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, params.max_iterations, static_cast<float>(params.tolerance),
               Spectra::SortRule::SmallestAlge);
  if (eigs.info() != Spectra::CompInfo::Successful)
    throw Error("eigenbasis: the Laplace-Beltrami eigensolver did not converge (" + std::to_string(nev) +
                " eigenpairs)");
  Ritz r;
  r.vectors = eigs.eigenvectors().template cast<double>();
  r.vectors.colwise().normalize();
  r.iterations = static_cast<int>(eigs.num_iterations());
  return r;
}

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
  // The shift in the spectrum's own unit, one eigenvalue spacing below 0
  // by default. Shift-invert sees 1 / (lambda - sigma), and single precision
  // resolves those only to about 1e-7 of the largest, 1 / |sigma| (the
  // constant function's): at sigma = -1e-3 on a unit-area mesh that largest
  // was 1,000 and the low eigenvalues came out a few per cent off (the 4th of
  // a cat proxy 22.5 instead of 21.6); at one spacing (-4 pi) they agree with
  // double precision to 3e-5.
  const double spacing = 4 * M_PI / lap.mass.sum();
  const double sigma = params.shift * spacing;
  ShiftInvertLdlt op(s);
  // Each vector normalised and its eigenvalue its Rayleigh quotient, in
  // double: accurate to the square of the vector's error, where Spectra's
  // single-precision Ritz values are good to about 1e-4. The vectors are
  // M-orthogonal to about 1e-6 (7e-7 on the sphere of the tests; a
  // Rayleigh-Ritz step in double would make that 1e-15 at three #V x k x k
  // products: 0.12 s for 200 eigenpairs of 5,000 vertices, most of what
  // single precision saves).
  const Ritz first = lanczos(op, params.k, n, sigma, params);
  Eigen::MatrixXd v = first.vectors;
  int iterations = first.iterations, recovered = 0;
  Eigen::VectorXd quotient = (v.cwiseProduct(s * v)).colwise().sum().transpose();
  // Lanczos can miss a copy of an eigenvalue: from one start vector, a
  // Krylov space holds one direction of each eigenspace, and the others
  // enter only through rounding, sometimes too late (the icosphere's
  // 7-fold l = 3 came out with a copy missing in one build and not in
  // another). The count of eigenvalues below the k-th found one, against
  // the found ones there, tells exactly how many are missing; a Lanczos
  // run on the operator deflated of the found vectors finds them, and the k
  // smallest of both are kept; again while the count shows some missing and
  // the last run found some (else an error, never a basis with a gap; each
  // run finds about one copy of each repeated eigenvalue, so a 5-fold one
  // can take several). On meshes without exact symmetry the count matches
  // at once, and the check costs one more factorisation.
  for (int round = 0, found = -1;; ++round) {
    // Below the k-th found eigenvalue less a thousandth of a spacing: its own
    // copies beyond the k-th may be left out (any k of a group that the
    // cut splits are the k smallest), and a near tie within that thousandth
    // is not worth a run.
    double tau = quotient.maxCoeff() - 1e-3 * spacing;
    const int below = eigenvalues_below(s, tau, spacing);
    const int missing = below - static_cast<int>((quotient.array() < tau).count());
    if (missing <= 0) break;
    const int nev = std::min(missing + 2, n - params.k - 2);
    if (found == 0 || nev < 1 || round == 20)
      throw Error("eigenbasis: " + std::to_string(missing) + " of the " + std::to_string(params.k) +
                  " smallest eigenpairs not found (" + std::to_string(round) + " deflated runs)");
    found = 0;
    DeflatedShiftInvert deflated(op, v);
    const Ritz more = lanczos(deflated, nev, n - params.k, sigma, params);
    const Eigen::MatrixXd& extra = more.vectors;
    iterations += more.iterations;
    const Eigen::VectorXd extra_q = (extra.cwiseProduct(s * extra)).colwise().sum().transpose();
    Eigen::MatrixXd all(n, v.cols() + extra.cols());
    all << v, extra;
    Eigen::VectorXd all_q(quotient.size() + extra_q.size());
    all_q << quotient, extra_q;
    std::vector<int> keep(static_cast<size_t>(all_q.size()));
    std::iota(keep.begin(), keep.end(), 0);
    std::stable_sort(keep.begin(), keep.end(), [&](int x, int y) { return all_q[x] < all_q[y]; });
    keep.resize(static_cast<size_t>(params.k));
    for (int j : keep) found += j >= params.k;
    recovered += found;
    for (int j = 0; j < params.k; ++j) {
      v.col(j) = all.col(keep[static_cast<size_t>(j)]);
      quotient[j] = all_q[keep[static_cast<size_t>(j)]];
    }
  }
  Eigenbasis basis;
  std::vector<int> order(static_cast<size_t>(quotient.size()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return quotient[x] < quotient[y]; });
  basis.values.resize(quotient.size());
  basis.vectors.resize(v.rows(), v.cols());
  for (size_t j = 0; j < order.size(); ++j) {
    const Eigen::Index jj = static_cast<Eigen::Index>(j);
    basis.values[jj] = quotient[order[j]];
    basis.vectors.col(jj) = inv_sqrt.cwiseProduct(v.col(order[j]));
  }
  basis.mass = lap.mass;
  basis.iterations = iterations;
  basis.recovered = recovered;
  // Sign convention (deterministic output): each eigenvector's largest |entry| positive.
  for (int j = 0; j < basis.vectors.cols(); ++j) {
    Eigen::Index at = 0;
    basis.vectors.col(j).cwiseAbs().maxCoeff(&at);
    if (basis.vectors(at, j) < 0) basis.vectors.col(j) *= -1;
  }
  return basis;
}

}  // namespace pfc
