#pragma once
// Orientation seen from observers: a check of correspondences that works
// where the bearings at the feature points (matching/orientation.h) cannot decide.
//
// Feature points are often limb tips; every geodesic leaves a tip up the
// limb, so the cyclic order of the bearings there says little, and a pair of
// legs matched to the mirrored legs passes the triple votes. Observers are
// points spread over the whole surface (matching/features.h: the first samples);
// from an observer on the torso the limbs lie in well separated directions.
//
// Given a set K of pairs believed correct, each observer y of S is located
// on S̃ by trilateration: ỹ is the observer of S̃ whose distances to the
// points of K on S̃ are nearest, in mean absolute difference, to those of y
// to the points of K on S. An orientation-preserving near-isometry maps the
// directions at y to those at ỹ by a rotation θ_y (the two tangent frames are
// arbitrary but both have the outward normal): θ_y is the circular median of
// the differences bearing_ỹ(b_k) - bearing_y(a_k) over K. A candidate pair
// (x, x̃) is then seen from every located observer farther than
// `min_distance`·s from x: the view is good when bearing_ỹ(x̃) - bearing_y(x)
// is within `max_residual` of θ_y, else bad. A mirrored candidate (a left
// leg matched to the right leg) is seen at the wrong angle from the observers
// that see the two legs apart.
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "io/matches.h"

namespace pfc {

struct ObserverParams {
  bool enabled = true;            // use observers when both sides have them
  double max_residual = 1.0;      // radians: a view farther than this from θ_y is bad
  double max_bad_fraction = 0.25; // a candidate with more bad views than this fraction is refused
  int min_kept = 4;               // K needs this many pairs before observers are located
  int min_views = 8;              // a candidate with fewer views is not judged
  double min_distance = 0.05;     // views from observers closer than this (fraction of s) are skipped
  // Two levels: once K has strict_min_kept pairs (0: never), a view is bad
  // beyond strict_residual and a candidate is refused beyond strict_max_bad.
  // A small K locates the observers roughly, hence the lenient level while
  // it grows; a large K locates them well, and a strict residual separates a
  // swapped pair of legs from a right one (horse0-horse6, 0.5 rad: 33-37 % of
  // a swapped pair's views bad, 9-21 % of a right pair's).
  double strict_residual = 0.5;   // radians
  double strict_max_bad = 0.35;
  int strict_min_kept = 20;
};

struct ObserverViews {
  int good = 0;
  int bad = 0;
};

// The observers of S located on S̃ for a growing set K (pairs added one at a
// time: the distance sums are kept, so adding a pair costs m_a x m_b).
class ObserverCheck {
 public:
  // `a`, `b`: the two sides (FeatureSide::observer_*); no views at all if a
  // side has no observers or `params.enabled` is false.
  ObserverCheck(const FeatureSide& a, const FeatureSide& b, const ObserverParams& params);

  // Whether the check can judge (observers on both sides, enabled).
  bool available() const { return available_; }
  // Adds a pair to K (indices into the two feature lists).
  void add(const FeaturePair& pair);
  // Empties K: the check as constructed, its storage kept (for reuse).
  void clear();
  const std::vector<FeaturePair>& kept() const { return kept_; }

  // The views of `cand` against K (none while K has fewer than min_kept pairs).
  ObserverViews views(const FeaturePair& cand);
  // Whether the views refuse `cand` under the params.
  bool rejects(const FeaturePair& cand);
  // Whether K is large enough for the strict level.
  bool strict() const;

  // For observer k of S, its partner on S̃ (-1: none, or K too small) and θ.
  int partner(int k);
  double rotation(int k);

 private:
  void locate();  // partner_ and theta_ for the current K
  // views(cand), counting until `stop(views so far, observers not yet seen)`.
  template <class Stop>
  ObserverViews count_views(const FeaturePair& cand, Stop stop);

  const FeatureSide& a_;
  const FeatureSide& b_;
  ObserverParams params_;
  bool available_ = false;
  std::vector<FeaturePair> kept_;
  // Stored observer-major (column = one observer of S, or one feature point)
  // so that the loops over observers read contiguous memory.
  Eigen::MatrixXd sum_;    // m_b x m_a: (ỹ, y) the sum over K of |g_a(a_k, y) - g_b(b_k, ỹ)|
  Eigen::MatrixXi count_;  // m_b x m_a: the number of finite terms in sum_ of pairs with some
                           // infinite distance (full_count_ counts the others, all finite)
  struct Transposed {
    Eigen::MatrixXd dist_a;  // m_a x |X|: a.observer_distances transposed
    Eigen::MatrixXd bear_a;  // m_a x |X|: a.observer_bearings transposed
    Eigen::MatrixXd bear_b;  // m_b x |X~|: b.observer_bearings transposed
  };
  std::shared_ptr<const Transposed> t_;  // shared by copies of a check (read only)
  bool partial_ = false;   // some pair had an infinite distance (count_ is not all 0)
  int full_count_ = 0;
  bool located_ = false;
  std::vector<int> partner_;
  std::vector<double> theta_;
  // Per observer of S, its circular median for one partner over kept_[0, covered):
  // the finite angle differences in kept_'s order and the cost of each (the
  // summed wrapped distances, added in that order). K grows by appending, so
  // while the partner stays a locate adds the new pairs' terms in O(|K|) and
  // the median is circular_median's (median_of_least of these costs).
  struct MedianState {
    int partner = -1;  // -1: none
    size_t covered = 0;
    std::vector<double> diffs, costs;
  };
  std::vector<MedianState> median_;
};

// The angle x wrapped into (-pi, pi].
double wrap_angle(double x);

// The circular median of `angles` (radians; finite ones outside [-pi, pi]
// count wrapped): the one of them whose summed wrapped distance to all of
// them (its cost) is least. 0 if empty.
//
// Ties are resolved by geometry, not by rounding. With an even count the
// least cost holds on the whole arc between the two middle angles, so those
// two tie in exact arithmetic and the rounding of the sums alone picked one
// (the first of least computed cost, before 2026-12-22): the pipeline's
// results then changed with the processor's instruction set (41 of the 88
// table pairs' Σ3). Angles whose cost is within median_tie_tolerance of the
// least count as tied, and the median is their mean direction (the midpoint
// of the two middle angles), or the first of them if that is not of least cost.
double circular_median(const std::vector<double>& angles);

// Costs within this of `least` tie (far above the sums' rounding, ~n^2 eps).
inline double median_tie_tolerance(double least) { return 1e-9 * (least + 1); }

// The median as circular_median resolves it, from each angle's cost
// (costs[i] of angles[i]; infinite: not a candidate). 0 if none is finite.
double median_of_least(const std::vector<double>& angles, const std::vector<double>& costs);

}  // namespace pfc
