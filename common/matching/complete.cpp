#include "matching/complete.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "core/error.h"
#include "matching/assign.h"
#include "matching/kernel.h"
#include "matching/orientation_options.h"

namespace pfc {

namespace {

// f(x) w.r.t. the matched points `anchors` (indices into `geo`), in their order.
std::vector<double> anchor_vector(int x, const std::vector<int>& anchors,
                                  const Eigen::MatrixXd& geo, double scale) {
  std::vector<double> f(anchors.size());
  for (size_t k = 0; k < anchors.size(); ++k) f[k] = 1.0 / (1.0 + geo(x, anchors[k]) / scale);
  return f;
}

// For each row, the column of least finite cost (ties: lowest), -1 if none.
std::vector<int> nearest_in_rows(const Eigen::MatrixXd& cost) {
  std::vector<int> best(cost.rows(), -1);
  for (Eigen::Index i = 0; i < cost.rows(); ++i) {
    double lo = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < cost.cols(); ++j)
      if (cost(i, j) < lo) {
        lo = cost(i, j);
        best[i] = static_cast<int>(j);
      }
  }
  return best;
}


// The feature points of one side, as the completion sees them.
struct SideView {
  const Eigen::MatrixXd& geo;             // |X| x |X| geodesics, mesh units
  const std::vector<FeatureType>& types;  // |X| entries
  double scale;                           // s, mesh units
};

// The still unmatched points of both sides (increasing indices), their
// vectors w.r.t. the anchors (in the anchors' order), Ψ, and the cost of
// an assignment (Ψ with mixed types forbidden unless allowed).
struct AnchorCosts {
  std::vector<int> rest_a, rest_b;  // indices into X and X̃
  Eigen::MatrixXd psi, cost;        // |rest_a| x |rest_b|
};

std::vector<int> unmatched(const std::vector<char>& matched) {
  std::vector<int> rest;
  for (int i = 0; i < static_cast<int>(matched.size()); ++i)
    if (!matched[i]) rest.push_back(i);
  return rest;
}

AnchorCosts anchor_costs(const std::vector<FeaturePair>& anchors, const std::vector<char>& matched_a,
                         const std::vector<char>& matched_b, const SideView& a, const SideView& b,
                         bool allow_mixed_types) {
  AnchorCosts c;
  c.rest_a = unmatched(matched_a);
  c.rest_b = unmatched(matched_b);
  if (c.rest_a.empty() || c.rest_b.empty()) return c;
  std::vector<int> anchors_a, anchors_b;
  for (const FeaturePair& p : anchors) {
    anchors_a.push_back(p.a);
    anchors_b.push_back(p.b);
  }
  std::vector<std::vector<double>> vec_a, vec_b;
  std::vector<FeatureType> types_a, types_b;  // of rest_a and rest_b
  for (int x : c.rest_a) {
    vec_a.push_back(anchor_vector(x, anchors_a, a.geo, a.scale));
    types_a.push_back(a.types[x]);
  }
  for (int x : c.rest_b) {
    vec_b.push_back(anchor_vector(x, anchors_b, b.geo, b.scale));
    types_b.push_back(b.types[x]);
  }
  c.psi = dissimilarity_matrix(vec_a, vec_b);
  c.cost = allow_mixed_types ? c.psi : forbid_mixed_types(c.psi, types_a, types_b);
  return c;
}

CompletionPair candidate(const AnchorCosts& c, int r, int q) {
  return {{c.rest_a[r], c.rest_b[q]}, c.psi(r, q)};
}

// The paper's candidates: symmetric nearest neighbours under the cost.
std::vector<CompletionPair> mutual_nearest(const AnchorCosts& c) {
  const std::vector<int> nn_a = nearest_in_rows(c.cost);
  const std::vector<int> nn_b = nearest_in_rows(c.cost.transpose());
  std::vector<CompletionPair> out;
  for (size_t r = 0; r < c.rest_a.size(); ++r) {
    const int q = nn_a[r];
    if (q < 0 || nn_b[q] != static_cast<int>(r)) continue;
    out.push_back(candidate(c, static_cast<int>(r), q));
  }
  return out;
}

// A further round's candidates: each point's k least-cost partners, both
// ways (matching/hungarian.h), or for k = 0 the assignment's pairs.
std::vector<CompletionPair> round_candidates(const AnchorCosts& c, int k) {
  std::vector<CompletionPair> out;
  if (k > 0) {
    for (const auto& rq : best_partners(c.cost, k)) out.push_back(candidate(c, rq.first, rq.second));
    return out;
  }
  const Assignment asg = solve_assignment(c.cost);
  for (size_t r = 0; r < c.rest_a.size(); ++r) {
    const int q = asg.row_to_col[r];
    if (q < 0 || !std::isfinite(c.cost(r, q))) continue;
    out.push_back(candidate(c, static_cast<int>(r), q));
  }
  return out;
}

// |g(x, .)/s - g~(x~, .)/s~| over the anchors' points, mean over the finite entries (0 if none).
double mean_residual(int x, int y, const std::vector<FeaturePair>& anchors, const SideView& a, const SideView& b) {
  double sum = 0;
  int n = 0;
  for (const FeaturePair& k : anchors) {
    const double ga = a.geo(x, k.a), gb = b.geo(y, k.b);
    if (!std::isfinite(ga) || !std::isfinite(gb)) continue;
    sum += std::abs(ga / a.scale - gb / b.scale);
    ++n;
  }
  return n > 0 ? sum / n : 0;
}

// The reach of CompletionParams::confirm on one side (`side_a`: the a
// points of the anchors, else the b points): the mean over the anchors of
// the geodesic distance to the nearest other anchor (mesh units); infinite
// with fewer than 2 anchors or none finite.
double confirm_reach(const std::vector<FeaturePair>& anchors, const Eigen::MatrixXd& geo, bool side_a) {
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < anchors.size(); ++i) {
    double lo = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < anchors.size(); ++j)
      if (j != i) lo = std::min(lo, side_a ? geo(anchors[i].a, anchors[j].a) : geo(anchors[i].b, anchors[j].b));
    if (std::isfinite(lo)) {
      sum += lo;
      ++n;
    }
  }
  return n > 0 ? sum / n : std::numeric_limits<double>::infinity();
}

// The growing set Σ2 + added pairs and its acceptance tests.
class Completion {
 public:
  Completion(const std::vector<FeaturePair>& sigma2, const SideView& a, const SideView& b,
             const Eigen::MatrixXd& bear_a, const Eigen::MatrixXd& bear_b, const CompletionParams& params,
             const OrientationParams& orientation, ObserverCheck& check)
      : a_(a), b_(b), bear_a_(bear_a), bear_b_(bear_b), params_(params), orientation_(orientation),
        check_(check), slack_(params.slack * 0.5 * (a.scale + b.scale)),
        matched_a_(a.geo.rows(), 0), matched_b_(b.geo.rows(), 0), anchors_(sigma2), kept_(sigma2),
        votes_(static_cast<size_t>(a.geo.rows()) * static_cast<size_t>(b.geo.rows())),
        votes_upto_(votes_.size(), 0) {
    for (const FeaturePair& p : sigma2) {
      if (p.a < 0 || p.a >= a.geo.rows() || p.b < 0 || p.b >= b.geo.rows())
        throw Error("complete: pair index out of range");
      matched_a_[p.a] = matched_b_[p.b] = 1;
      check_.add(p);
    }
    if (params.confirm) {
      reach_a_ = confirm_reach(anchors_, a.geo, true);
      reach_b_ = confirm_reach(anchors_, b.geo, false);
    }
  }

  // Costs of the unmatched points w.r.t. every pair kept so far.
  AnchorCosts costs() const {
    return anchor_costs(kept_, matched_a_, matched_b_, a_, b_, params_.allow_mixed_types);
  }

  // Examines `candidates` by increasing Ψ (ties: in the given order); returns how many were kept.
  size_t examine(std::vector<CompletionPair> candidates) {
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const CompletionPair& l, const CompletionPair& r) { return l.cost < r.cost; });
    const size_t before = added_.size();
    for (const CompletionPair& cand : candidates) accept(cand);
    return added_.size() - before;
  }

  const std::vector<CompletionPair>& added() const { return added_; }

 private:
  void accept(const CompletionPair& cand) {
    if (matched_a_[cand.pair.a] || matched_b_[cand.pair.b]) return;
    for (const FeaturePair& p : kept_)
      if (pair_consistency(a_.geo(cand.pair.a, p.a), b_.geo(cand.pair.b, p.b), slack_) < params_.tau) return;
    // orientation_votes(cand.pair, kept_), from the pairs kept since this candidate was last voted on.
    const size_t key = static_cast<size_t>(cand.pair.a) * static_cast<size_t>(b_.geo.rows()) + cand.pair.b;
    OrientationVotes& v = votes_[key];
    const OrientationVotes more =
        orientation_votes_from(cand.pair, kept_, votes_upto_[key], bear_a_, bear_b_, orientation_);
    v.agree += more.agree;
    v.disagree += more.disagree;
    votes_upto_[key] = kept_.size();
    if (orientation_rejects(v, orientation_)) return;
    if (check_.available() && check_.rejects(cand.pair)) return;
    if (params_.confirm && !(near_kept(cand.pair) && best_of_both(cand.pair))) return;
    kept_.push_back(cand.pair);
    check_.add(cand.pair);
    added_.push_back(cand);
    matched_a_[cand.pair.a] = matched_b_[cand.pair.b] = 1;
  }

  // CompletionParams::confirm, locality: both points lie within the reach of a pair kept so far.
  bool near_kept(const FeaturePair& p) const {
    bool near_a = false, near_b = false;
    for (const FeaturePair& k : kept_) {
      near_a = near_a || a_.geo(p.a, k.a) <= reach_a_;
      near_b = near_b || b_.geo(p.b, k.b) <= reach_b_;
      if (near_a && near_b) return true;
    }
    return false;
  }

  // CompletionParams::confirm, mutual best: no feature point of S~ (matched
  // or not, of x's type unless mixed types are allowed) fits x better than
  // x~ does, and none of S fits x~ better than x does.
  bool best_of_both(const FeaturePair& p) const {
    const double own = mean_residual(p.a, p.b, anchors_, a_, b_);
    for (int y = 0; y < static_cast<int>(b_.geo.rows()); ++y)
      if (y != p.b && (params_.allow_mixed_types || b_.types[y] == a_.types[p.a]) &&
          mean_residual(p.a, y, anchors_, a_, b_) < own)
        return false;
    for (int x = 0; x < static_cast<int>(a_.geo.rows()); ++x)
      if (x != p.a && (params_.allow_mixed_types || a_.types[x] == b_.types[p.b]) &&
          mean_residual(x, p.b, anchors_, a_, b_) < own)
        return false;
    return true;
  }

  const SideView a_, b_;
  const Eigen::MatrixXd& bear_a_;
  const Eigen::MatrixXd& bear_b_;
  const CompletionParams& params_;
  const OrientationParams& orientation_;
  ObserverCheck& check_;
  const double slack_;  // mesh units
  std::vector<char> matched_a_, matched_b_;
  const std::vector<FeaturePair> anchors_;  // Σ2
  // CompletionParams::confirm's reach on each side (mesh units), from anchors_.
  double reach_a_ = std::numeric_limits<double>::infinity(), reach_b_ = std::numeric_limits<double>::infinity();
  std::vector<FeaturePair> kept_;  // Σ2, then the added pairs
  std::vector<CompletionPair> added_;
  // Per candidate (a, b) (index a |X~| + b): its orientation votes against kept_[0, votes_upto_).
  std::vector<OrientationVotes> votes_;
  std::vector<size_t> votes_upto_;
};

std::vector<CompletionPair> complete_impl(
    const std::vector<FeaturePair>& sigma2, const Eigen::MatrixXd& geo_a,
    const Eigen::MatrixXd& geo_b, const Eigen::MatrixXd& bear_a, const Eigen::MatrixXd& bear_b,
    const std::vector<FeatureType>& types_a, const std::vector<FeatureType>& types_b,
    double scale_a, double scale_b, const CompletionParams& params,
    const OrientationParams& orientation, ObserverCheck& check) {
  if (!(params.tau > 0 && params.tau < 1))
    throw Error("complete: tau must lie in (0, 1), got " + std::to_string(params.tau));
  if (!(scale_a > 0) || !(scale_b > 0)) throw Error("complete: scales must be > 0");
  if (!(params.slack >= 0)) throw Error("complete: slack must be >= 0");
  if (static_cast<int>(types_a.size()) != geo_a.rows() || static_cast<int>(types_b.size()) != geo_b.rows())
    throw Error("complete: feature types and geodesic matrices differ in size");
  if (sigma2.empty()) return {};
  Completion completion(sigma2, {geo_a, types_a, scale_a}, {geo_b, types_b, scale_b}, bear_a, bear_b, params,
                        orientation, check);
  // Round -1 is the paper's step (anchors Σ2, symmetric nearest neighbours);
  // each further round takes every pair kept so far as an anchor, until one adds nothing.
  for (int round = -1; round < params.rounds; ++round) {
    const AnchorCosts c = completion.costs();
    if (c.rest_a.empty() || c.rest_b.empty()) break;
    const size_t n_added =
        completion.examine(round < 0 ? mutual_nearest(c) : round_candidates(c, params.candidates));
    if (round >= 0 && n_added == 0) break;
  }
  return completion.added();
}

}  // namespace

std::vector<CompletionPair> complete_correspondences(
    const std::vector<FeaturePair>& sigma2, const Eigen::MatrixXd& geo_a,
    const Eigen::MatrixXd& geo_b, const std::vector<FeatureType>& types_a,
    const std::vector<FeatureType>& types_b, double scale_a, double scale_b,
    const CompletionParams& params) {
  OrientationParams off;
  off.enabled = false;
  return complete_correspondences(sigma2, geo_a, geo_b, Eigen::MatrixXd(), Eigen::MatrixXd(), types_a,
                                  types_b, scale_a, scale_b, params, off);
}

std::vector<CompletionPair> complete_correspondences(
    const std::vector<FeaturePair>& sigma2, const Eigen::MatrixXd& geo_a,
    const Eigen::MatrixXd& geo_b, const Eigen::MatrixXd& bear_a, const Eigen::MatrixXd& bear_b,
    const std::vector<FeatureType>& types_a, const std::vector<FeatureType>& types_b,
    double scale_a, double scale_b, const CompletionParams& params,
    const OrientationParams& orientation) {
  const FeatureSide none;
  ObserverParams off;
  off.enabled = false;
  ObserverCheck check(none, none, off);
  return complete_impl(sigma2, geo_a, geo_b, bear_a, bear_b, types_a, types_b, scale_a, scale_b,
                       params, orientation, check);
}

std::vector<CompletionPair> complete_correspondences(
    const std::vector<FeaturePair>& sigma2, const FeatureSide& a, const FeatureSide& b,
    const CompletionParams& params, const OrientationParams& orientation,
    const ObserverParams& observers) {
  const std::vector<FeatureType> types_a = feature_types(a), types_b = feature_types(b);
  ObserverParams obs = observers;
  obs.enabled = observers.enabled && orientation.enabled;
  ObserverCheck check(a, b, obs);
  return complete_impl(sigma2, a.geodesics, b.geodesics, a.bearings, b.bearings, types_a, types_b,
                       a.scale, b.scale, params, orientation, check);
}


namespace {

// `override_value` if set, else the number or boolean at history[stage][key], else `fallback`.
template <class T>
T recorded(const std::optional<T>& override_value, const json& history, const char* stage, const char* key,
           T fallback) {
  if (override_value) return *override_value;
  if (history.contains(stage) && history[stage].contains(key)) {
    const json& v = history[stage][key];
    if (std::is_same<T, bool>::value ? v.is_boolean() : v.is_number()) return v.get<T>();
  }
  return fallback;
}

json params_json(const CompletionParams& c, const CompleteStageParams& params, double extend_slack) {
  const VerificationParams& v = params.verification;
  json pj{{"tau", c.tau},
          {"allow_mixed_types", c.allow_mixed_types},
          {"vector", "f_k = 1/(1 + g(x, c_k)/s), k over sigma2 in order"},
          {"dissimilarity", "mean_absolute_difference"},
          {"rounds", c.rounds},
          {"candidates", c.candidates},
          {"slack", c.slack},
          {"select", params.selection.select},
          {"select_margin", params.selection.margin},
          {"select_agreement", params.selection.agreement},
          {"extend", params.selection.extend},
          {"extend_slack", extend_slack},
          {"extend_confirm", params.selection.extend_confirm},
          {"verify", v.enabled},
          {"verify_exclusion", v.exclusion},
          {"verify_ratio", v.ratio},
          {"verify_min_pairs", v.min_pairs},
          {"scale", to_string(params.selection.scale)},
          {"resolve_orientation", params.selection.orientation.enabled},
          {"resolve_residual", params.selection.orientation.residual},
          {"resolve_max_bad", params.selection.orientation.max_bad},
          {"resolve_ratio", params.selection.orientation.ratio},
          {"resolve_exclusion", params.selection.orientation.exclusion},
          {"resolve_min_view_fraction", params.selection.orientation.min_view_fraction},
          {"resolve_min_distance", params.selection.orientation.min_distance},
          {"resolve_min_pairs", params.selection.orientation.min_pairs}};
  add_orientation_params(pj, params.orientation);
  add_observer_params(pj, params.observers);
  return pj;
}

}  // namespace

Matches run_complete(Matches m, const CompleteStageParams& params) {
  CompletionParams c = params.completion;
  c.tau = recorded(params.tau, m.history, "kernel", "tau", c.tau);
  c.slack = recorded(params.slack, m.history, "kernel", "slack", c.slack);
  c.allow_mixed_types = recorded(params.allow_mixed_types, m.history, "assign", "allow_mixed_types",
                                 c.allow_mixed_types);
  if (!(c.tau > 0 && c.tau < 1)) throw Error("tau must lie in (0, 1)");
  VerificationParams verify = params.verification;
  verify.allow_mixed_types = c.allow_mixed_types;
  SelectionParams select = params.selection;
  select.extend_slack = recorded(params.extend_slack, m.history, "kernel", "separation", select.extend_slack);
  SelectionResult sel = complete_and_select(m, c, params.orientation, params.observers, verify, select);
  const KernelOutcome& best = sel.best;
  const size_t n_sigma2 = m.pairs.size();
  m.stage = "sigma3";
  m.pairs = best.pairs;
  m.rejected = best.dropped;
  m.proposals.clear();
  m.history["complete"] = params_json(c, params, select.extend_slack);
  m.summary = json{{"n_sigma2", n_sigma2},
                   {"kernel_chosen", sel.chosen},
                   {"kernel_chosen_by_size", sel.chosen_by_size},
                   {"n_kernel", best.n_kernel},
                   {"n_added", best.n_added},
                   {"n_completed", best.n_completed},
                   {"n_removed_by_verification", best.dropped.size()},
                   {"n_removed_by_orientation", best.orientation_dropped.size()},
                   {"n_extended", best.n_extended},
                   {"n_pairs", m.pairs.size()},
                   {"kernels_tried", sel.sizes.size()},
                   {"verification_floor", best.unverified},
                   {"scale", to_string(sel.scale_used)},
                   {"verified_sizes", sel.sizes}};
  if (!best.orientation.empty()) m.summary["orientation"] = best.orientation;
  // A result whose verification stopped at its floor with pairs still
  // contradicting each other is not verified: said where users look. (In
  // the whole study 8 of 352 runs, all partial 3; 5 of them have C > 0.03,
  // 3 of those C > 0.5.)
  if (best.unverified) {
    if (!m.warnings.is_array()) m.warnings = json::array();
    const int floor = verification_floor(verify);
    m.warnings.push_back(json{
        {"code", "sigma3_unverified"},
        {"severity", "untrusted"},
        {"n_pairs", m.pairs.size()},
        {"min_pairs", floor},
        {"message", "the verification stopped at its floor of " + std::to_string(floor) +
                        " pairs with pairs still contradicting each other: Σ3 is not verified, it may not be "
                        "trusted"}});
  }
  return m;
}

}  // namespace pfc
