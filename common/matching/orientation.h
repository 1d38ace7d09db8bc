#pragma once
// Orientation consistency of correspondences: the fix pfc adds for the
// paper's "symmetric inconsistency" (a map that is correct on one part and
// mirrored on another). Geodesic distances cannot tell left from right; the
// cyclic order of geodesic directions around a point can: an orientation-
// preserving near-isometry keeps it, a mirror reverses it.
//
// For three pairs p, q, r of a correspondence set and anchor p, the sign of
// sin(bearing_p(q) - bearing_p(r)) on S and on S̃ (bearings: the directions at
// p's points in which the geodesics to q's and r's points leave, in frames
// with outward normals; see matching/features.h) agree for a consistent triple and
// disagree for a mirrored one. A triple is decisive at an anchor when both
// |sin| >= min_sin (directions not nearly parallel on either surface).
#include <vector>

#include <Eigen/Core>

#include "io/matches.h"

namespace pfc {

struct OrientationParams {
  bool enabled = true;        // check orientation (needs bearings on both sides)
  double min_sin = 0.1;       // |sin| of the angle between two bearings for a decisive vote
  double max_disagree = 0.15; // reject a candidate when more than this fraction of decisive votes disagree
  int min_votes = 2;          // ... and it has at least this many decisive votes
};

struct OrientationVotes {
  int agree = 0;
  int disagree = 0;
};

// Votes of candidate `cand` against every two pairs of `kept` (each triple
// voted at its three anchors). `bear_a`, `bear_b`: |X| x |X| and |X̃| x |X̃|.
OrientationVotes orientation_votes(const FeaturePair& cand, const std::vector<FeaturePair>& kept,
                                   const Eigen::MatrixXd& bear_a, const Eigen::MatrixXd& bear_b,
                                   const OrientationParams& params);

// The votes of `cand` against the two pairs of `kept` whose later one lies
// at index >= `first`: orientation_votes(cand, kept) is the sum of
// orientation_votes(cand, kept[0, first)) and these (a kept set grown by
// appending updates its votes from the new pairs only).
OrientationVotes orientation_votes_from(const FeaturePair& cand, const std::vector<FeaturePair>& kept,
                                        size_t first, const Eigen::MatrixXd& bear_a,
                                        const Eigen::MatrixXd& bear_b, const OrientationParams& params);

// Whether `votes` reject a candidate under `params`.
bool orientation_rejects(const OrientationVotes& votes, const OrientationParams& params);

}  // namespace pfc
