#pragma once
// Orientation as a property of a whole result (pfc's addition, after the
// completion and verification of each kernel; used by matching/selection.h).
//
// A set of correspondences between two near-isometric surfaces is either
// direct or mirrored as a whole:
//   direct   — the map keeps the orientation of the two surfaces given by
//              their outward normals (the normals pfc computes from the
//              faces, which the mesh reader orients outward): seen from
//              outside, the counter-clockwise order of the directions from a
//              point to others is the same on S and on S̃;
//   mirrored — the map reverses it, as a reflection does (left and right
//              swapped throughout: on a mirror-symmetric shape, the map
//              composed with the symmetry).
// The checks while a kernel grows (matching/orientation.h and
// orientation_observers.h) judge each new pair against the pairs kept so
// far; on a small kernel they are loose, and a result can end up mixing
// direct and mirrored pairs (a left ear matched to the right one in an
// otherwise direct map). Here the whole result is judged at once.
//
// Evidence (over the result as given):
//  - triple votes: for every three pairs and each of them as anchor, whether
//    the cyclic order of the bearings agrees (direct) or is reversed
//    (mirrored) on the two surfaces (matching/orientation.h, decisive votes
//    only);
//  - observer views under two models: each observer y of S is located on S̃
//    by trilateration against ALL pairs of the result (as in
//    orientation_observers.h); a direct map turns the directions at y by an
//    angle, bearing_ỹ = bearing_y + θ_y, a mirrored one reverses them,
//    bearing_ỹ = θ_y − bearing_y; θ_y is the circular median over the
//    result's pairs, and a pair's view from y is bad when its residual
//    exceeds `residual` (radians). Views nearer than `min_distance`·s to the
//    pair's point are skipped.
// The kept orientation is the one the evidence favours: the score
//   d = (bad fraction mirrored − bad fraction direct) + (agree − disagree)/(agree + disagree)
// (each term in [−1, 1], a term without evidence is 0) is >= 0 for direct,
// < 0 for mirrored; `margin` = |d| / (the number of terms with evidence).
//
// Resolution: under the kept orientation's observer model, the pair with the
// largest bad-view fraction is dropped while that fraction exceeds
// `max_bad` (and it is seen by at least `min_view_fraction` of the located
// observers), the observers relocated and the fractions recomputed after each
// drop; never below `min_pairs` pairs. The pairs dropped are the minority
// orientation (or pairs no consistent map explains).
#include <string>
#include <vector>

#include "io/matches.h"
#include "matching/orientation.h"
#include "matching/orientation_observers.h"

namespace pfc {

enum class Orientation { Direct, Mirrored };
std::string to_string(Orientation orientation);  // "direct" | "mirrored"

struct ResultOrientationParams {
  bool enabled = true;              // judge and resolve the whole result
  double residual = 0.5;            // radians: a view farther than this from the observer's fit is bad
  double max_bad = 0.35;            // only a pair with a larger fraction of bad views (kept orientation) ...
  double ratio = 0.95;              // ... and more than this times its best alternative's is dropped
  double exclusion = 0.3;           // fraction of s: alternatives are feature points farther than this away
  bool allow_mixed_types = false;   // alternatives of either type (else the pair's point's type)
  double min_view_fraction = 0.25;  // judge a pair only if seen by this fraction of the located observers
  double min_distance = 0.05;       // fraction of s: views from observers this near the pair's point are skipped
  int min_pairs = 4;                // never drop below this many pairs
};

// What the whole-result check found.
struct ResultOrientation {
  bool judged = false;                     // some evidence (bearings or observers) was available
  Orientation kept = Orientation::Direct;
  OrientationVotes triples;                // decisive triple votes over the whole input result
  ObserverViews direct, mirrored;          // views of all input pairs under the two models
  double score = 0;                        // d above (>= 0: direct)
  double margin = 0;                       // |d| per term with evidence, in [0, 1]
  std::vector<int> kept_pairs;             // indices into the input pairs, increasing
  std::vector<int> dropped;                // indices into the input pairs, in the order of removal
  std::vector<double> dropped_bad;         // the bad-view fraction of each when it was dropped
  std::vector<double> dropped_alt;         // ... and the least of its alternatives' (see above)
};

// Judges and resolves `pairs` (indices into the two sides' feature lists)
// with the sides' bearings and observers (`orientation` gives min_sin of the
// triple votes). Nothing is dropped when disabled or without observers.
ResultOrientation resolve_orientation(const std::vector<FeaturePair>& pairs, const FeatureSide& a,
                                      const FeatureSide& b, const OrientationParams& orientation,
                                      const ResultOrientationParams& params);

// The summary record of `r` for the pairs `pairs` (the same input as given to
// resolve_orientation): {"kept", "judged", "score", "margin", "triple_votes":
// {"agree", "disagree"}, "observer_views": {"direct": {"good", "bad"},
// "mirrored": {...}}, "mixed", "dropped": [{"a", "b", "vertex_a",
// "vertex_b", "bad_fraction"}]} (see FORMATS.md).
json to_json(const ResultOrientation& r, const std::vector<MatchPair>& pairs, const FeatureSide& a,
             const FeatureSide& b);

}  // namespace pfc
