#pragma once
// Leave-one-out verification of a set of correspondences (pfc's addition,
// after the completion).
//
// A correct pair (x, x̃) of a set K is the best explanation of itself by the
// other pairs: with the feature vectors f_k = 1/(1 + g(., c_k)/s) over the
// pairs c_k of K \ {(x, x̃)} (as in matching/complete.h), x̃ is nearer to x under Ψ
// than every other feature point of S̃ is, and x nearer to x̃ than every
// other feature point of S. A near miss (a neighbouring feature point), a
// mirrored pair and a pair of a wrong cluster are contradicted: some point
// far from x̃ (or from x) fits the distances to the other pairs better.
//
// For each pair i of K, own_i = Ψ(x_i, x̃_i) and alt_i = the least Ψ of x_i
// to a point of S̃ farther than `exclusion`·s̃ from x̃_i, or of x̃_i to a point
// of S farther than `exclusion`·s from x_i (same type as the pair's point
// unless mixed types are allowed). The pair is contradicted when
// own_i > ratio · alt_i. The most contradicted pair (largest own/alt; ties:
// lowest index) is removed and everything is recomputed, until no pair is
// contradicted or `min_pairs` remain (then `floor_reached` tells whether
// some of the rest are still contradicted).
//
// On TOSCA (22 pairs of poses) it removes mostly mismatches and flips; on the
// hardest pairs it removes most of a wrong kernel, leaving few pairs.
#include <vector>

#include <Eigen/Core>

#include "io/matches.h"

namespace pfc {

struct VerificationParams {
  bool enabled = true;
  double exclusion = 0.05;  // fraction of s: alternatives nearer than this to the pair's point don't count
  double ratio = 1.0;       // contradicted when own > ratio * alt (>= 1 keeps ties)
  int min_pairs = 4;        // never remove below this many pairs
  bool allow_mixed_types = false;
};

struct VerificationResult {
  std::vector<int> kept;     // indices into the input pairs, increasing
  std::vector<int> removed;  // in the order of removal
  std::vector<double> removed_ratio;  // own/alt of each removed pair when it was removed
  // The removal stopped at the floor (min_pairs) with pairs still
  // contradicted: the kept pairs are not verified (on TOSCA such a set is
  // usually wrong: half a body cut off, partial 50 %).
  bool floor_reached = false;
};

// The fewest pairs the verification leaves: min_pairs, but never below 2.
inline int verification_floor(const VerificationParams& params) { return params.min_pairs > 2 ? params.min_pairs : 2; }

// `geo_a`/`geo_b`: |X| x |X| and |X̃| x |X̃| geodesics (mesh units, inf =
// unreachable); `types_*` one entry per feature; `scale_*` > 0.
// Throws pfc::Error on an index out of range or a scale not > 0.
VerificationResult verify_correspondences(const std::vector<FeaturePair>& pairs,
                                          const Eigen::MatrixXd& geo_a, const Eigen::MatrixXd& geo_b,
                                          const std::vector<FeatureType>& types_a,
                                          const std::vector<FeatureType>& types_b, double scale_a,
                                          double scale_b, const VerificationParams& params = {});

}  // namespace pfc
