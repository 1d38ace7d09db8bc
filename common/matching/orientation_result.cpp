#include "matching/orientation_result.h"

#include <cmath>
#include <limits>

#include "core/error.h"

namespace pfc {

std::string to_string(Orientation orientation) {
  return orientation == Orientation::Direct ? "direct" : "mirrored";
}

namespace {

// Decisive triple votes over every three of `pairs`, each triple voted at its
// three anchors once.
OrientationVotes all_triple_votes(const std::vector<FeaturePair>& pairs, const FeatureSide& a,
                                  const FeatureSide& b, const OrientationParams& orientation) {
  OrientationVotes total;
  if (a.bearings.size() == 0 || b.bearings.size() == 0) return total;
  OrientationParams on = orientation;
  on.enabled = true;
  for (size_t i = 0; i + 2 < pairs.size(); ++i) {
    const std::vector<FeaturePair> later(pairs.begin() + i + 1, pairs.end());
    const OrientationVotes v = orientation_votes(pairs[i], later, a.bearings, b.bearings, on);
    total.agree += v.agree;
    total.disagree += v.disagree;
  }
  return total;
}

// The observers of S located on S̃ against a set of live pairs, and the
// views of those pairs under the direct or the mirrored model.
class ResultObservers {
 public:
  ResultObservers(const std::vector<FeaturePair>& pairs, const FeatureSide& a, const FeatureSide& b,
                  const ResultOrientationParams& params)
      : pairs_(pairs), a_(a), b_(b), params_(params), live_(pairs.size(), 1) {
    const Eigen::Index ma = a.observer_distances.cols(), mb = b.observer_distances.cols();
    available_ = ma > 0 && mb > 0 &&
                 a.observer_distances.rows() == static_cast<Eigen::Index>(a.features.size()) &&
                 b.observer_distances.rows() == static_cast<Eigen::Index>(b.features.size()) &&
                 a.observer_bearings.rows() == a.observer_distances.rows() &&
                 a.observer_bearings.cols() == ma &&
                 b.observer_bearings.rows() == b.observer_distances.rows() &&
                 b.observer_bearings.cols() == mb;
    if (!available_) return;
    sum_ = Eigen::MatrixXd::Zero(mb, ma);
    count_ = Eigen::MatrixXi::Zero(mb, ma);
    for (size_t i = 0; i < pairs.size(); ++i) accumulate(static_cast<int>(i), +1);
    n_live_ = static_cast<int>(pairs.size());
  }

  bool available() const { return available_; }

  void remove(int i) {
    if (!live_[i]) return;
    live_[i] = 0;
    --n_live_;
    if (available_) accumulate(i, -1);
  }

  // One located observer: observer k of S, its partner q on S̃ and the fitted angle.
  struct Located {
    int k, q;
    double theta;
  };

  // The observers located against the live pairs, with θ under `model`.
  std::vector<Located> locate(Orientation model) const {
    std::vector<Located> out;
    if (!available_ || n_live_ < 3) return out;
    const Eigen::Index ma = sum_.cols(), mb = sum_.rows();
    std::vector<double> fit;
    for (Eigen::Index k = 0; k < ma; ++k) {
      int q = -1;
      double best = std::numeric_limits<double>::infinity();
      for (Eigen::Index r = 0; r < mb; ++r) {
        if (count_(r, k) < n_live_) continue;  // every live pair must reach both observers
        const double cost = sum_(r, k) / n_live_;
        if (cost < best) {
          best = cost;
          q = static_cast<int>(r);
        }
      }
      if (q < 0) continue;
      fit.clear();
      for (size_t i = 0; i < pairs_.size(); ++i) {
        if (!live_[i]) continue;
        const double d = difference(pairs_[i].a, pairs_[i].b, static_cast<int>(k), q, model);
        if (!std::isnan(d)) fit.push_back(d);
      }
      if (fit.size() < 3) continue;
      out.push_back({static_cast<int>(k), q, circular_median(fit)});
    }
    return out;
  }

  // The views of the pair (x, x̃) (feature indices) from the located observers.
  ObserverViews views(int x, int xt, const std::vector<Located>& located, Orientation model) const {
    ObserverViews v;
    const double near = params_.min_distance * a_.scale;
    for (const Located& l : located) {
      const double d = difference(x, xt, l.k, l.q, model);
      if (std::isnan(d) || !(a_.observer_distances(x, l.k) >= near)) continue;
      if (std::abs(wrap_angle(d - l.theta)) <= params_.residual)
        ++v.good;
      else
        ++v.bad;
    }
    return v;
  }

 private:
  // bearing_ỹ(x̃) ∓ bearing_y(x) (direct: minus, mirrored: plus), wrapped; NaN if undefined.
  double difference(int x, int xt, int k, int q, Orientation model) const {
    const double u = a_.observer_bearings(x, k), w = b_.observer_bearings(xt, q);
    if (!std::isfinite(u) || !std::isfinite(w)) return std::numeric_limits<double>::quiet_NaN();
    return wrap_angle(model == Orientation::Direct ? w - u : w + u);
  }

  void accumulate(int i, int sign) {
    const Eigen::Index ma = sum_.cols(), mb = sum_.rows();
    const FeaturePair& p = pairs_[i];
    for (Eigen::Index k = 0; k < ma; ++k) {
      const double u = a_.observer_distances(p.a, k);
      if (!std::isfinite(u)) continue;
      for (Eigen::Index r = 0; r < mb; ++r) {
        const double v = b_.observer_distances(p.b, r);
        if (!std::isfinite(v)) continue;
        sum_(r, k) += sign * std::abs(v - u);
        count_(r, k) += sign;
      }
    }
  }

  const std::vector<FeaturePair>& pairs_;
  const FeatureSide& a_;
  const FeatureSide& b_;
  const ResultOrientationParams& params_;
  bool available_ = false;
  std::vector<char> live_;
  int n_live_ = 0;
  Eigen::MatrixXd sum_;    // m_b x m_a: (ỹ, y) the sum over live pairs of |g_a(a_k, y) - g_b(b_k, ỹ)|
  Eigen::MatrixXi count_;  // m_b x m_a: the number of finite terms in sum_
};

double bad_fraction(const ObserverViews& v) {
  const int n = v.good + v.bad;
  return n > 0 ? static_cast<double>(v.bad) / n : 0.0;
}

}  // namespace

ResultOrientation resolve_orientation(const std::vector<FeaturePair>& pairs, const FeatureSide& a,
                                      const FeatureSide& b, const OrientationParams& orientation,
                                      const ResultOrientationParams& params) {
  ResultOrientation r;
  for (size_t i = 0; i < pairs.size(); ++i) r.kept_pairs.push_back(static_cast<int>(i));
  if (!params.enabled) return r;
  for (const FeaturePair& p : pairs)
    if (p.a < 0 || p.a >= static_cast<int>(a.features.size()) || p.b < 0 ||
        p.b >= static_cast<int>(b.features.size()))
      throw Error("orientation: pair index out of range");
  r.triples = all_triple_votes(pairs, a, b, orientation);
  ResultObservers obs(pairs, a, b, params);
  for (Orientation model : {Orientation::Direct, Orientation::Mirrored}) {
    const std::vector<ResultObservers::Located> located = obs.locate(model);
    ObserverViews& t = model == Orientation::Direct ? r.direct : r.mirrored;
    for (const FeaturePair& p : pairs) {
      const ObserverViews v = obs.views(p.a, p.b, located, model);
      t.good += v.good;
      t.bad += v.bad;
    }
  }
  int terms = 0;
  const int n_votes = r.triples.agree + r.triples.disagree;
  if (n_votes > 0) {
    r.score += static_cast<double>(r.triples.agree - r.triples.disagree) / n_votes;
    ++terms;
  }
  if (r.direct.good + r.direct.bad > 0 && r.mirrored.good + r.mirrored.bad > 0) {
    r.score += bad_fraction(r.mirrored) - bad_fraction(r.direct);
    ++terms;
  }
  r.judged = terms > 0;
  r.kept = r.score >= 0 ? Orientation::Direct : Orientation::Mirrored;
  r.margin = terms > 0 ? std::abs(r.score) / terms : 0.0;
  if (!obs.available()) return r;

  // The drops: the pair whose views under the kept model are worst compared
  // with its best alternative partner (another feature point far from it, on
  // either side), while that gap exceeds params.gain.
  const double ex_a = params.exclusion * a.scale, ex_b = params.exclusion * b.scale;
  std::vector<char> live(pairs.size(), 1);
  int n_live = static_cast<int>(pairs.size());
  while (n_live > std::max(params.min_pairs, 3)) {
    const std::vector<ResultObservers::Located> located = obs.locate(r.kept);
    const double min_views = params.min_view_fraction * static_cast<double>(located.size());
    auto judged_fraction = [&](int x, int xt, double& f) {
      const ObserverViews v = obs.views(x, xt, located, r.kept);
      const int n = v.good + v.bad;
      if (n == 0 || n < min_views) return false;
      f = bad_fraction(v);
      return true;
    };
    int worst = -1;
    double worst_ratio = params.ratio, worst_own = 0, worst_alt = 0;
    for (size_t i = 0; i < pairs.size(); ++i) {
      if (!live[i]) continue;
      const FeaturePair& p = pairs[i];
      double own = 0;
      if (!judged_fraction(p.a, p.b, own) || !(own > params.max_bad)) continue;
      double alt = 1.0;
      for (int y = 0; y < static_cast<int>(b.features.size()); ++y) {
        if (!(b.geodesics(p.b, y) > ex_b)) continue;
        if (!params.allow_mixed_types && b.features[y].type != a.features[p.a].type) continue;
        double f = 0;
        if (judged_fraction(p.a, y, f)) alt = std::min(alt, f);
      }
      for (int x = 0; x < static_cast<int>(a.features.size()); ++x) {
        if (!(a.geodesics(p.a, x) > ex_a)) continue;
        if (!params.allow_mixed_types && a.features[x].type != b.features[p.b].type) continue;
        double f = 0;
        if (judged_fraction(x, p.b, f)) alt = std::min(alt, f);
      }
      if (own > worst_ratio * alt) {
        worst_ratio = own / std::max(alt, 1e-12);
        worst = static_cast<int>(i);
        worst_own = own;
        worst_alt = alt;
      }
    }
    if (worst < 0) break;
    live[worst] = 0;
    --n_live;
    obs.remove(worst);
    r.dropped.push_back(worst);
    r.dropped_bad.push_back(worst_own);
    r.dropped_alt.push_back(worst_alt);
  }
  r.kept_pairs.clear();
  for (size_t i = 0; i < pairs.size(); ++i)
    if (live[i]) r.kept_pairs.push_back(static_cast<int>(i));
  return r;
}

json to_json(const ResultOrientation& r, const std::vector<MatchPair>& pairs, const FeatureSide& a,
             const FeatureSide& b) {
  json dropped = json::array();
  for (size_t k = 0; k < r.dropped.size(); ++k) {
    const FeaturePair& p = pairs.at(r.dropped[k]).pair;
    dropped.push_back({{"a", p.a},
                       {"b", p.b},
                       {"vertex_a", a.features.at(p.a).vertex},
                       {"vertex_b", b.features.at(p.b).vertex},
                       {"bad_fraction", r.dropped_bad[k]},
                       {"alternative_bad_fraction", r.dropped_alt[k]}});
  }
  return json{{"kept", to_string(r.kept)},
              {"judged", r.judged},
              {"score", r.score},
              {"margin", r.margin},
              {"triple_votes", {{"agree", r.triples.agree}, {"disagree", r.triples.disagree}}},
              {"observer_views",
               {{"direct", {{"good", r.direct.good}, {"bad", r.direct.bad}}},
                {"mirrored", {{"good", r.mirrored.good}, {"bad", r.mirrored.bad}}}}},
              {"mixed", !r.dropped.empty()},
              {"dropped", dropped}};
}

}  // namespace pfc
