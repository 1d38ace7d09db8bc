#include "matching/selection.h"

#include <algorithm>
#include <utility>

#include "core/error.h"
#include "core/parallel.h"
#include "matching/assign.h"
#include "matching/complete.h"
#include "matching/distinct.h"

namespace pfc {

ScaleMode parse_scale_mode(const std::string& name) {
  if (name == "own") return ScaleMode::Own;
  if (name == "common") return ScaleMode::Common;
  if (name == "auto") return ScaleMode::Auto;
  throw Error("unknown scale mode \"" + name + "\" (expected own, common or auto)");
}

std::string to_string(ScaleMode mode) {
  switch (mode) {
    case ScaleMode::Common: return "common";
    case ScaleMode::Auto: return "auto";
    default: return "own";
  }
}

std::vector<std::vector<MatchPair>> kernels_to_try(const std::vector<MatchPair>& sigma2,
                                                   const std::vector<std::vector<MatchPair>>& proposals,
                                                   bool with_proposals) {
  auto key_of = [](const std::vector<MatchPair>& k) {
    std::vector<std::pair<int, int>> key;
    for (const MatchPair& p : k) key.push_back({p.pair.a, p.pair.b});
    return key;
  };
  std::vector<std::vector<MatchPair>> kernels{sigma2};
  if (!with_proposals) return kernels;
  DistinctSets<std::pair<int, int>> seen;
  seen.insert(key_of(sigma2));
  for (const std::vector<MatchPair>& k : proposals)
    if (!k.empty() && seen.insert(key_of(k))) kernels.push_back(k);
  return kernels;
}

int choose_outcome(const std::vector<KernelOutcome>& outcomes, double margin) {
  int chosen = -1;
  for (size_t k = 0; k < outcomes.size(); ++k) {
    const KernelOutcome& o = outcomes[k];
    if (chosen >= 0) {
      const KernelOutcome& best = outcomes[chosen];
      const bool more = static_cast<double>(o.pairs.size()) > margin * best.pairs.size();
      const bool verified_instead = best.unverified && !o.unverified && o.pairs.size() >= best.pairs.size();
      if (!more && !verified_instead) continue;
    }
    chosen = static_cast<int>(k);
  }
  return chosen;
}

namespace {

// How `o` relates to the pair p: +1 it has a pair near p at both ends, -1 a
// pair near p at one end and far at the other, 0 neither.
int relation(const FeaturePair& p, const KernelOutcome& o, const FeatureSide& a, const FeatureSide& b,
             double exclusion_a, double exclusion_b) {
  bool contradicts = false;
  for (const MatchPair& q : o.pairs) {
    const bool near_a = a.geodesics(p.a, q.pair.a) <= exclusion_a;
    const bool near_b = b.geodesics(p.b, q.pair.b) <= exclusion_b;
    if (near_a && near_b) return 1;
    if (near_a != near_b) contradicts = true;
  }
  return contradicts ? -1 : 0;
}

}  // namespace

int choose_by_agreement(const std::vector<KernelOutcome>& outcomes, int chosen, double margin,
                        const FeatureSide& a, const FeatureSide& b, double exclusion_a, double exclusion_b) {
  if (chosen < 0 || chosen >= static_cast<int>(outcomes.size())) return chosen;
  const KernelOutcome& c = outcomes[chosen];
  std::vector<int> peers;  // the comparable outcomes, the chosen one included
  for (size_t k = 0; k < outcomes.size(); ++k) {
    const KernelOutcome& o = outcomes[k];
    if (margin * static_cast<double>(o.pairs.size()) >= static_cast<double>(c.pairs.size()) &&
        (!o.unverified || c.unverified))
      peers.push_back(static_cast<int>(k));
  }
  auto rel = [&](const MatchPair& p, int k) {
    return relation(p.pair, outcomes[k], a, b, exclusion_a, exclusion_b);
  };
  bool contradicted = false;
  for (int k : peers) {
    if (k == chosen) continue;
    for (const MatchPair& p : c.pairs)
      if (rel(p, k) < 0) {
        contradicted = true;
        break;
      }
    if (contradicted) break;
  }
  if (!contradicted) return chosen;
  int best = chosen;
  long best_score = 0;
  bool first = true;
  for (int k : peers) {
    long score = 0;
    for (int j : peers)
      if (j != k)
        for (const MatchPair& p : outcomes[k].pairs) score += rel(p, j);
    if (first || score > best_score || (score == best_score && k == chosen)) {
      best = k;
      best_score = score;
      first = false;
    }
  }
  return best;
}

namespace {

// `base` and the pairs the completion from its pairs adds (origin Completion).
std::vector<MatchPair> with_completion(const std::vector<MatchPair>& base, const FeatureSide& a,
                                       const FeatureSide& b, const CompletionParams& completion,
                                       const OrientationParams& orientation, const ObserverParams& observers) {
  std::vector<FeaturePair> anchors;
  for (const MatchPair& p : base) anchors.push_back(p.pair);
  std::vector<MatchPair> all = base;
  for (const CompletionPair& c : complete_correspondences(anchors, a, b, completion, orientation, observers)) {
    MatchPair p;
    p.pair = c.pair;
    p.cost = c.cost;
    p.origin = PairOrigin::Completion;
    all.push_back(p);
  }
  return all;
}

// `all` verified, then judged for orientation as a whole.
struct Judged {
  VerificationResult checked;
  std::vector<MatchPair> verified;  // all[checked.kept]
  ResultOrientation orientation;    // of `verified`
  bool judged = false;              // the orientation check ran
  std::vector<MatchPair> kept() const {
    std::vector<MatchPair> out;
    for (int i : orientation.kept_pairs) out.push_back(verified[i]);
    return out;
  }
};

Judged verify_and_judge(const std::vector<MatchPair>& all, const FeatureSide& a, const FeatureSide& b,
                        const OrientationParams& orientation, const VerificationParams& verification,
                        const ResultOrientationParams& whole) {
  std::vector<FeaturePair> flat;
  for (const MatchPair& p : all) flat.push_back(p.pair);
  Judged j;
  j.checked = verify_correspondences(flat, a.geodesics, b.geodesics, feature_types(a), feature_types(b), a.scale,
                                     b.scale, verification);
  std::vector<FeaturePair> verified_flat;
  for (int i : j.checked.kept) {
    j.verified.push_back(all[i]);
    verified_flat.push_back(all[i].pair);
  }
  ResultOrientationParams judge = whole;
  judge.enabled = whole.enabled && orientation.enabled;
  judge.allow_mixed_types = verification.allow_mixed_types;
  j.orientation = resolve_orientation(verified_flat, a, b, orientation, judge);
  j.judged = judge.enabled;
  return j;
}

// Every kernel completed and verified with the sides' scales as given.
std::vector<KernelOutcome> complete_each(const std::vector<std::vector<MatchPair>>& kernels,
                                         const FeatureSide& a, const FeatureSide& b,
                                         const CompletionParams& completion,
                                         const OrientationParams& orientation,
                                         const ObserverParams& observers,
                                         const VerificationParams& verification,
                                         const ResultOrientationParams& whole, int threads) {
  std::vector<KernelOutcome> outcomes(kernels.size());
  parallel_strided(kernels.size(), worker_threads(threads, kernels.size()), [&](std::size_t k) {
    const std::vector<MatchPair>& kernel = kernels[k];
    KernelOutcome& o = outcomes[k];
    const std::vector<MatchPair> all = with_completion(kernel, a, b, completion, orientation, observers);
    const Judged j = verify_and_judge(all, a, b, orientation, verification, whole);
    for (int i : j.checked.removed) o.dropped.push_back(all[i]);
    o.pairs = j.kept();
    for (int i : j.orientation.dropped) o.orientation_dropped.push_back(j.verified[i]);
    if (j.judged) o.orientation = to_json(j.orientation, j.verified, a, b);
    o.n_kernel = kernel.size();
    o.n_added = all.size() - kernel.size();
    o.n_completed = all.size();
    o.unverified = j.checked.floor_reached;
  });
  return outcomes;
}

// The outcome `o` extended (see "Extension" in selection.h): its pairs are
// the anchors of a completion whose tau test has the slack `slack` (fraction
// of the mean s), the union verified and judged for orientation; kept when
// it ends with more pairs than `o`.
void extend_outcome(KernelOutcome& o, const FeatureSide& a, const FeatureSide& b,
                    const CompletionParams& completion, double slack, bool confirm,
                    const OrientationParams& orientation,
                    const ObserverParams& observers, const VerificationParams& verification,
                    const ResultOrientationParams& whole) {
  if (o.pairs.empty()) return;
  CompletionParams c = completion;
  c.slack = slack;
  c.confirm = confirm;
  const std::vector<MatchPair> all = with_completion(o.pairs, a, b, c, orientation, observers);
  const size_t n_added = all.size() - o.pairs.size();
  if (n_added == 0) return;
  const Judged j = verify_and_judge(all, a, b, orientation, verification, whole);
  std::vector<MatchPair> kept = j.kept();
  if (kept.size() <= o.pairs.size()) return;  // the extension must add pairs, or the result stays
  const size_t n_before = o.pairs.size();
  for (int i : j.checked.removed) o.dropped.push_back(all[i]);
  o.orientation_dropped.clear();
  for (int i : j.orientation.dropped) o.orientation_dropped.push_back(j.verified[i]);
  if (j.judged) o.orientation = to_json(j.orientation, j.verified, a, b);
  o.pairs = std::move(kept);
  o.n_extended = static_cast<long>(o.pairs.size()) - static_cast<long>(n_before);
  o.n_added += n_added;
  o.n_completed += n_added;
}

}  // namespace

SelectionResult complete_and_select(const Matches& m, const CompletionParams& completion,
                                    const OrientationParams& orientation, const ObserverParams& observers,
                                    const VerificationParams& verification, const SelectionParams& params) {
  if (!(params.margin >= 1)) throw Error("select: margin must be >= 1");
  const std::vector<std::vector<MatchPair>> kernels = kernels_to_try(m.pairs, m.proposals, params.select);
  FeatureSide a = m.a, b = m.b;
  auto run = [&](ScaleMode scale) {
    if (scale == ScaleMode::Common) a.scale = b.scale = 0.5 * (m.a.scale + m.b.scale);
    std::vector<KernelOutcome> outcomes =
        complete_each(kernels, a, b, completion, orientation, observers, verification, params.orientation,
                      params.threads);
    SelectionResult r;
    r.scale_used = scale;
    for (const KernelOutcome& o : outcomes) r.sizes.push_back(o.pairs.size());
    r.chosen = r.chosen_by_size = choose_outcome(outcomes, params.margin);
    if (params.agreement)
      r.chosen = choose_by_agreement(outcomes, r.chosen, params.margin, a, b, verification.exclusion * a.scale,
                                     verification.exclusion * b.scale);
    if (r.chosen >= 0) r.best = std::move(outcomes[r.chosen]);
    if (params.extend && r.chosen >= 0)
      extend_outcome(r.best, a, b, completion, params.extend_slack, params.extend_confirm, orientation, observers, verification,
                     params.orientation);
    return r;
  };
  SelectionResult result = run(params.scale == ScaleMode::Common ? ScaleMode::Common : ScaleMode::Own);
  if (params.scale == ScaleMode::Auto && result.best.unverified) {
    SelectionResult common = run(ScaleMode::Common);
    if (!common.best.unverified || common.best.pairs.size() > result.best.pairs.size())
      result = std::move(common);
  }
  return result;
}

}  // namespace pfc
