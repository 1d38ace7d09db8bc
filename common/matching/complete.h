#pragma once
// The final correspondences Σ3 ⊇ Σ2 (paper section 3.2, "Final
// Correspondences"): a modified geodesic triangulation.
//
// The rejected points X_R (features of S in no pair of Σ2) and X̃_R get
// feature vectors with respect to the matched points of Σ2, in Σ2's order
// (not sorted): f(x) = (1/(1 + g(x, c_k)/s))_k, k = 0 .. |Σ2|-1, with g the
// geodesic distance between feature points (mesh units) and s the scale of
// that surface. Ψ is the mean absolute difference over the |Σ2| entries (as for
// Σ1). A candidate (x, x̃) is a pair of symmetric nearest neighbours under Ψ:
// x̃ is the nearest of x among X̃_R and x the nearest of x̃ among X_R (only
// partners of the same type unless mixed types are allowed; ties: lower
// index). Candidates are examined by increasing Ψ (ties: lower index into X)
// and kept only if c >= tau (see matching/kernel.h) with EVERY pair of Σ2 and with every
// candidate kept before. The vectors are computed once w.r.t. Σ2 (the added
// pairs do not extend them). Hence Σ3 satisfies c_ij >= tau for all its pairs.
//
// Further rounds (pfc's addition, `rounds`): every pair kept so far becomes
// an anchor, the vectors of the still unmatched points are recomputed, and
// the candidates (each point's `candidates` least-Ψ partners both ways, or
// the Hungarian assignment) are examined by increasing Ψ with the same tests;
// until a round adds nothing. A small Σ2 clustered on a few limbs places the
// far points poorly; the anchors added by each round spread over the shape.
//
// The stage's entry point is run_complete (at the end of the file): the
// completion and verification of every kernel to try (matching/selection.h).
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "io/matches.h"
#include "matching/orientation.h"
#include "matching/orientation_observers.h"
#include "matching/selection.h"
#include "matching/verification.h"

namespace pfc {

struct CompletionParams {
  double tau = 0.75;               // stretching tolerance, 0 < tau < 1 (as for the kernel)
  bool allow_mixed_types = false;  // let a minimum match a maximum
  int rounds = 10;                 // further rounds after the paper's step: the still unmatched points,
                                   // vectors w.r.t. ALL pairs kept so far, Hungarian assignment, same tests
  int candidates = 3;              // in the further rounds, each point's this many least-Ψ partners (both
                                   // ways) are candidates instead of the Hungarian assignment (0)
  double slack = 0;                // delta of pair_consistency (matching/kernel.h), fraction of (s_a + s_b)/2
  // A candidate (x, x~) must also be confirmed by the initial pairs (the
  // anchors it was given): locality, x lies within r of the point on S of
  // a pair kept so far and x~ within r~ of one on S~, r (r~) the mean over
  // the anchors of the distance to the nearest other anchor on S (S~); and
  // mutual best, with the mean residual |g(x, c_k)/s - g~(x~, c~_k)/s~| over
  // the anchors k, no feature point of S~ (matched or not, x's type unless
  // mixed types are allowed) has a smaller one from x than x~ has, and no
  // point of S from x~ than x has. The extension's precision test
  // (matching/selection.h); with fewer than 2 anchors only mutual best.
  bool confirm = false;
};

// An added correspondence and its Ψ.
struct CompletionPair {
  FeaturePair pair;  // indices into X and X̃
  double cost = 0;   // Ψ of the vectors w.r.t. Σ2
};

// The pairs to add to `sigma2` (indices into the |X| x |X| `geo_a` and
// |X̃| x |X̃| `geo_b`, mesh units; `types_a`/`types_b` |X| and |X̃| entries;
// `scale_a`/`scale_b` mesh units), in the order they were accepted. Empty if
// Σ2 is empty. Throws pfc::Error if tau is not in (0, 1) or a scale is not > 0.
std::vector<CompletionPair> complete_correspondences(
    const std::vector<FeaturePair>& sigma2, const Eigen::MatrixXd& geo_a,
    const Eigen::MatrixXd& geo_b, const std::vector<FeatureType>& types_a,
    const std::vector<FeatureType>& types_b, double scale_a, double scale_b,
    const CompletionParams& params = {});

// The same, and a candidate is also refused when its orientation votes
// against Σ2 and the pairs added before reject it (matching/orientation.h).
std::vector<CompletionPair> complete_correspondences(
    const std::vector<FeaturePair>& sigma2, const Eigen::MatrixXd& geo_a,
    const Eigen::MatrixXd& geo_b, const Eigen::MatrixXd& bear_a, const Eigen::MatrixXd& bear_b,
    const std::vector<FeatureType>& types_a, const std::vector<FeatureType>& types_b,
    double scale_a, double scale_b, const CompletionParams& params,
    const OrientationParams& orientation);

// The same on two sides (geodesics, bearings and observers of `a` and `b`),
// and a candidate is also refused when the observers located by Σ2 and the
// pairs added before see it mirrored (matching/orientation_observers.h; when
// orientation and observers are enabled and both sides have observers).
std::vector<CompletionPair> complete_correspondences(
    const std::vector<FeaturePair>& sigma2, const FeatureSide& a, const FeatureSide& b,
    const CompletionParams& params, const OrientationParams& orientation,
    const ObserverParams& observers);

// What pfc-complete runs. Unset overrides take what the input's history
// records (its "kernel" tau and slack, its "assign" allow_mixed_types), else
// the value in `completion`.
struct CompleteStageParams {
  CompletionParams completion;
  std::optional<double> tau;               // --tau
  std::optional<double> slack;             // --slack
  std::optional<bool> allow_mixed_types;   // --allow-mixed-types (also the verification's)
  std::optional<double> extend_slack;      // --extend-slack (default: the kernel's separation)
  VerificationParams verification;
  SelectionParams selection;
  OrientationParams orientation;
  // The completion's lenient observer level is looser than the kernel's (1.0 rad): the
  // verification after it catches the near misses and wrong clusters a loose
  // check lets through, and a strict check refuses right pairs while the
  // observers are located by a few kernel pairs only (cat0-cat9: 8 -> 17 pairs).
  ObserverParams observers = lenient_observers();

  static ObserverParams lenient_observers() {
    ObserverParams o;
    o.max_residual = 1.5;
    return o;
  }
};

// pfc-complete: Σ3 from Σ2 (`sigma2`, with its sides, proposals and
// history): every kernel to try completed and verified, one chosen
// (complete_and_select of matching/selection.h). Its pairs become the
// pairs, the pairs its verification removed "rejected"; no proposals.
// Stage "sigma3", history "complete" = the parameters used (the overrides
// resolved), and a summary (n_sigma2, kernel_chosen, n_kernel, n_added,
// n_completed, n_removed_by_verification, n_pairs, kernels_tried,
// verification_floor, scale, verified_sizes).
// Throws pfc::Error if the resolved tau is not in (0, 1).
Matches run_complete(Matches sigma2, const CompleteStageParams& params);

}  // namespace pfc
