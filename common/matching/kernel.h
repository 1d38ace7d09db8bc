#pragma once
// The near-isometric kernel Σ2 ⊆ Σ1 (paper section 3.2, "Isometric
// Correspondences"): the spectral method of Leordeanu & Hebert (2005) as used
// by Huang et al. (2008).
//
// For pairs i != j of Σ1, c_ij = min(g(c_i,c_j)/g(c̃_i,c̃_j), g(c̃_i,c̃_j)/g(c_i,c_j))
// (in [0, 1], 1 = isometric). The consistency matrix M (n x n, symmetric,
// non-negative) is
//   M_ij = w(c_ij) if c_ij >= tau, else 0      (i != j)
//   M_ii = 1
// with w(c) = c ("ratio", default) or (c - tau)/(1 - tau) ("linear", 0 at the
// threshold). The diagonal is a constant: adding a multiple of the identity
// does not change the eigenvectors, it only keeps M + its shifts positive so the
// power iteration converges (1 = the consistency of a pair with itself).
// The principal eigenvector x (unit L2 norm, non-negative: power iteration
// from the all-ones vector) ranks the pairs; greedy acceptance then takes the
// pairs by decreasing x_i (ties: lower index first) and keeps a pair iff it is
// consistent (c_ij >= tau) with every pair already kept and uses no feature
// point already used. Hence every two pairs of Σ2 satisfy c_ij >= tau.
//
// Separation (pfc's addition): feature points nearly coincide at claws and
// heads (TOSCA cat: nearest feature 0.002 s away), where the ratio of their
// distances is noise and a cluster of such pairs supports itself into the top
// of the eigenvector. Two pairs closer than `separation`·s on S or on S̃ give
// each other no support in M and the kernel keeps at most one of them; the
// completion (matching/complete.h) then adds the points of the clusters.
//
// The stage's entry point is run_kernel (at the end of the file).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/matches.h"
#include "matching/orientation.h"
#include "matching/orientation_observers.h"

namespace pfc {

// The consistency c of two pairs whose points are d_a apart on S and d_b
// apart on S̃ (same units): min(d_a/d_b, d_b/d_a) in [0, 1]. Both 0 or both
// unreachable (inf): 1; exactly one 0 or unreachable: 0.
// With `slack` delta >= 0 (mesh units), the ratios are of d + delta:
// min((d_a + delta)/(d_b + delta), (d_b + delta)/(d_a + delta)); delta absorbs
// the placement error of nearly coincident feature points, whose distance
// ratio says nothing (0 < delta: both 0 give 1, one 0 no longer 0).
double pair_consistency(double d_a, double d_b, double slack = 0);

// How M weighs a consistent entry.
enum class KernelWeight {
  Ratio,  // M_ij = c_ij
  Linear  // M_ij = (c_ij - tau) / (1 - tau)
};
KernelWeight parse_kernel_weight(const std::string& name);  // "ratio" | "linear"; throws pfc::Error
std::string to_string(KernelWeight weight);

struct KernelParams {
  double tau = 0.75;                         // stretching tolerance, 0 < tau < 1 (paper: 0.72 .. 0.83)
  KernelWeight weight = KernelWeight::Ratio;  // entry of M for a consistent pair
  int max_iterations = 10000;                // power iteration: most iterations
  double tolerance = 1e-12;                  // power iteration: stop when the L2 change is below
  int restarts = 100;                        // greedy runs, run k first accepting the k-th best pair;
                                             // the largest result wins (ties: first run)
  int passes = 4;                            // greedy passes over the pairs per run (until one adds nothing)
  double separation = 0.03;                  // fraction of s (as slack): two pairs whose points lie closer
                                             // than this on S or on S~ give each other no support in M, and
                                             // the kernel keeps at most one of them (0: off)
  double slack = 0;                          // delta of pair_consistency, fraction of s (the mean of the
                                             // two sides' scales; mesh units where no sides are given)
  int proposals = 8;                         // KernelResult::proposals: at most this many distinct kernels
  bool rejudge = false;                      // judge a run's first pairs (accepted before the orientation
                                             // and observer checks could judge them) against its whole
                                             // kernel, and redo the run without those refused (better on
                                             // clean pairs, worse on degraded ones: see README)
};

// The n x n matrix of c_ij for `pairs` (n entries, indices into the rows and
// columns of the |X| x |X| `geo_a` and |X̃| x |X̃| `geo_b`, mesh units).
// The diagonal is 1.
// `slack`: delta of pair_consistency, mesh units.
Eigen::MatrixXd consistency_matrix(const std::vector<FeaturePair>& pairs,
                                   const Eigen::MatrixXd& geo_a, const Eigen::MatrixXd& geo_b,
                                   double slack = 0);

// What the kernel found.
struct KernelResult {
  std::vector<int> accepted;    // indices into the input pairs, in acceptance order
  std::vector<int> rejected;    // the other indices, increasing
  Eigen::VectorXd eigenvector;  // n entries: principal eigenvector of M, unit norm, >= 0
  double eigenvalue = 0;        // its eigenvalue (Rayleigh quotient)
  int iterations = 0;           // power iterations used
  // The distinct kernels of the greedy runs (each in acceptance order), by
  // decreasing size (ties: earlier run first), at most params.proposals of
  // them; the first is `accepted` when proposals >= 1. Each satisfies
  // everything `accepted` does: the completion may choose among them
  // (matching/complete.h, matching/verification.h).
  std::vector<std::vector<int>> proposals;
};

// The greedy spectral kernel on `pairs` (see the top of the file).
// Throws pfc::Error if tau is not in (0, 1).
KernelResult extract_kernel(const std::vector<FeaturePair>& pairs, const Eigen::MatrixXd& geo_a,
                            const Eigen::MatrixXd& geo_b, const KernelParams& params = {});

// The same, and greedy acceptance also refuses a pair whose orientation votes
// against the pairs already kept reject it (matching/orientation.h; needs the
// bearings of both sides, else no orientation check).
KernelResult extract_kernel(const std::vector<FeaturePair>& pairs, const Eigen::MatrixXd& geo_a,
                            const Eigen::MatrixXd& geo_b, const Eigen::MatrixXd& bear_a,
                            const Eigen::MatrixXd& bear_b, const KernelParams& params,
                            const OrientationParams& orientation);

// The same on two sides (their geodesics and bearings), and greedy
// acceptance also refuses a pair that the observers of the pairs kept see
// mirrored (matching/orientation_observers.h; when both sides have observers and
// orientation and observers are enabled).
KernelResult extract_kernel(const std::vector<FeaturePair>& pairs, const FeatureSide& a,
                            const FeatureSide& b, const KernelParams& params,
                            const OrientationParams& orientation, const ObserverParams& observers);

// The general form: geodesics and bearings as given, observers of the sides.
KernelResult extract_kernel(const std::vector<FeaturePair>& pairs, const Eigen::MatrixXd& geo_a,
                            const Eigen::MatrixXd& geo_b, const Eigen::MatrixXd& bear_a,
                            const Eigen::MatrixXd& bear_b, const FeatureSide& side_a,
                            const FeatureSide& side_b, const KernelParams& params,
                            const OrientationParams& orientation, const ObserverParams& observers);

// What pfc-kernel runs.
struct KernelStageParams {
  KernelParams kernel;            // the main run (its weight: --weight)
  OrientationParams orientation;  // the orientation check of the greedy acceptance
  ObserverParams observers;       // the observer check of the greedy acceptance
  bool use_alternatives = true;   // choose among the assignment and the alternatives of Σ1
  // The weights of M whose kernels are proposed (kernel.weight's run first,
  // then one run for each other weight listed; only when kernel.proposals > 0).
  std::vector<KernelWeight> proposal_weights{KernelWeight::Ratio, KernelWeight::Linear};
  int threads = 0;                // runs at once, 0 = all cores (the result does not depend on it)
};

// The parameters as echoed in the output (tau, weight, ..., proposal_weights,
// then those of the orientation and observer checks).
json to_json(const KernelStageParams& params);

// pfc-kernel: Σ2 from Σ1 (`sigma1`, read with its sides and alternatives).
// The main run's kernel becomes the pairs (in acceptance order), its other
// pairs "rejected" (each scored by its eigenvector entry); the proposals are
// the distinct kernels of all runs (the main run's first; a kernel already
// proposed by an earlier run is not repeated). Stage "sigma2", history
// "kernel" = to_json(params), and a summary (n_input_pairs, n_pairs,
// n_rejected, n_proposals, eigenvalue, power_iterations).
Matches run_kernel(Matches sigma1, const KernelStageParams& params);

}  // namespace pfc
