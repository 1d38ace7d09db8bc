#pragma once
// Choosing Σ3 among several kernels (pfc's addition, used by pfc-complete).
//
// Each kernel to try (Σ2 first, then the distinct proposals of the kernel
// stage) is completed (matching/complete.h), verified (matching/verification.h)
// and judged as a whole for orientation (matching/orientation_result.h: the
// pairs of the minority orientation are dropped). The
// result of the first is kept unless a later one ends with more than
// `margin` times as many pairs, or the one kept so far is unverified (its
// verification stopped at the floor with pairs still contradicted) and the
// later one is verified with at least as many pairs.
//
// Conflicting results of comparable size (`agreement`): the size rule cannot
// tell two results apart whose sizes lie within `margin` of each other, and
// on a nearly symmetric shape a kernel with a wrong seed (one hind paw matched
// to the other) completes to a group of pairs that agree among themselves in
// distances and orientation. So when a result comparable to the chosen one
// (at least 1/margin its size, verified unless the chosen one is not)
// contradicts it, the comparable result the others confirm most is kept:
// each of its pairs (x, x̃) scores, against each other comparable result, +1
// when that result has a pair within e of both x and x̃, -1 when it has a pair
// within e of one of them and farther than e from the other, else 0
// (e = the verification's exclusion · s of each side); ties keep the
// size rule's choice.
//
// Extension (`extend`): the chosen result, verified and judged, is the
// best evidence there is: many pairs spread over the shape. Its pairs become
// the anchors of one more completion (matching/complete.h, the same rounds,
// candidates, orientation and observer checks), whose tau test adds
// `extend_slack`·s to both distances (pair_consistency's delta). Feature
// points of two meshings of one surface lie a few hundredths of s apart
// from each other's image; between two points closer than a few times that,
// the distance ratio is noise, and the plain tau test refuses most points
// of a cluster (claws, face) once one of them is matched: the completion
// stops. The kernel's `separation` (pairs closer than it give each other no
// support) is that scale, and pfc-complete takes it from the input's history.
// The union is verified and judged for orientation as every result is, and
// replaces the chosen result when it ends with more pairs. Only the chosen
// result is extended, so the choice among kernels does not change.
// With `extend_confirm` each candidate must also be confirmed by the chosen
// pairs (CompletionParams::confirm: near a pair kept so far on both sides,
// and the two points each other's best fit to the anchors' distances): the
// unconfirmed extension added imprecise pairs far from every anchor and
// near misses (docs/DESIGN.md, "The count").
//
// The scale s of the vectors f = 1/(1 + g/s) in the completion and the
// verification: each side's own sqrt(area) (Own), the mean of the two
// (Common: the kernel's tau test compares raw geodesic lengths too, and a
// partial surface's own s is too small for its geodesics), or Own and then
// Common when the result chosen with Own is unverified (Auto).
#include <string>
#include <vector>

#include "io/matches.h"
#include "matching/orientation.h"
#include "matching/orientation_observers.h"
#include "matching/orientation_result.h"
#include "matching/verification.h"

namespace pfc {

struct CompletionParams;  // matching/complete.h

enum class ScaleMode { Own, Common, Auto };
ScaleMode parse_scale_mode(const std::string& name);  // "own" | "common" | "auto"; throws pfc::Error
std::string to_string(ScaleMode mode);

struct SelectionParams {
  bool select = true;      // try the proposals too (false: Σ2 only)
  double margin = 1.25;    // >= 1, see above
  ScaleMode scale = ScaleMode::Own;
  int threads = 0;         // kernels completed at once; 0 = all cores (the result does not depend on it)
  bool agreement = true;   // among contradicting results of comparable size, keep the most confirmed (above)
  // Each verified result judged as a whole and its minority orientation
  // dropped (matching/orientation_result.h) before the choice, so that the
  // kernels are ranked by their orientation-consistent size.
  ResultOrientationParams orientation;
  // Extension of the chosen result (see "Extension" above): its pairs are
  // the anchors of a further completion whose tau test adds `extend_slack`
  // to both distances (pair_consistency's delta, fraction of the mean s),
  // then the whole is verified and judged for orientation again.
  bool extend = true;
  double extend_slack = 0.03;  // pfc-complete: the kernel's separation recorded in the input
  bool extend_confirm = true;  // the extension's candidates pass CompletionParams::confirm
};

// One kernel completed and verified.
struct KernelOutcome {
  std::vector<MatchPair> pairs;    // kept: the kernel's, then the added ones (origin Completion)
  std::vector<MatchPair> dropped;  // removed by the verification, in the order of removal
  size_t n_kernel = 0, n_added = 0, n_completed = 0;
  bool unverified = false;  // the verification stopped at its floor, pairs still contradicted
  std::vector<MatchPair> orientation_dropped;  // verified pairs of the minority orientation, in order of removal
  json orientation = json::object();  // the record of matching/orientation_result.h (to_json), {} if off
  long n_extended = 0;  // pairs the extension added, net of what its verification and orientation dropped
};

struct SelectionResult {
  KernelOutcome best;
  int chosen = -1;             // index into the kernels tried (0 = Σ2)
  std::vector<size_t> sizes;   // pairs each kernel tried ended with (at the scale used)
  int chosen_by_size = -1;     // the size rule's choice (differs from chosen when agreement overruled it)
  ScaleMode scale_used = ScaleMode::Own;
};

// Σ2 and the non-empty proposals that differ from it and from each other as
// sets of (a, b) pairs, in order; Σ2 alone when `with_proposals` is false.
std::vector<std::vector<MatchPair>> kernels_to_try(const std::vector<MatchPair>& sigma2,
                                                   const std::vector<std::vector<MatchPair>>& proposals,
                                                   bool with_proposals);

// The index of the outcome kept by the rule above; -1 if `outcomes` is empty.
int choose_outcome(const std::vector<KernelOutcome>& outcomes, double margin);

// The outcome kept among `outcomes` when the size rule chose `chosen` (see
// "Conflicting results" above; `exclusion_a`/`_b` in mesh units, the sides'
// geodesics give the distances between feature points). Returns `chosen`
// when no comparable outcome contradicts it or when `chosen` < 0.
int choose_by_agreement(const std::vector<KernelOutcome>& outcomes, int chosen, double margin,
                        const FeatureSide& a, const FeatureSide& b, double exclusion_a, double exclusion_b);

// Completes, verifies and chooses; `m` holds Σ2 (pairs), its proposals and
// both sides. Throws pfc::Error on bad parameters.
SelectionResult complete_and_select(const Matches& m, const CompletionParams& completion,
                                    const OrientationParams& orientation, const ObserverParams& observers,
                                    const VerificationParams& verification, const SelectionParams& params);

}  // namespace pfc
