#include "matching/orientation_observers.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace pfc {

double wrap_angle(double x) {
  const double two_pi = 2 * M_PI;
  // The common case (a difference of two wrapped angles) without fmod.
  if (x > -M_PI && x <= M_PI) return x;
  if (x > M_PI && x <= 3 * M_PI) {
    const double y = x - two_pi;
    if (y > -M_PI && y <= M_PI) return y;
  } else if (x > -3 * M_PI && x <= -M_PI) {
    const double y = x + two_pi;
    if (y > -M_PI && y <= M_PI) return y;
  }
  double y = std::fmod(x + M_PI, two_pi);
  if (y < 0) y += two_pi;
  return y - M_PI;
}

namespace {

// |wrap_angle(u - t)| for u, t in [-pi, pi], bit for bit: u - t lies in
// [-2 pi, 2 pi], and shifting it by 2 pi is exact there (Sterbenz), so
// wrap_angle takes one of these three branches.
inline double abs_wrapped_difference(double u, double t) {
  const double d = u - t;
  double r = d > M_PI ? d - 2 * M_PI : d;
  r = d <= -M_PI ? d + 2 * M_PI : r;
  return std::abs(r);
}

// The cost of `t` as circular_median defines it: the summed wrapped distance
// to every angle, in their order (angles and t in [-pi, pi]).
double circular_cost(const std::vector<double>& angles, double t) {
  double cost = 0;
  for (double u : angles) cost += abs_wrapped_difference(u, t);
  return cost;
}

// The direct definition for angles some of which are not finite (ties: the first).
double circular_median_any(const std::vector<double>& angles) {
  double best = 0, best_cost = std::numeric_limits<double>::infinity();
  for (double t : angles) {
    double cost = 0;
    for (double u : angles) cost += std::abs(wrap_angle(u - t));
    if (cost < best_cost) {
      best_cost = cost;
      best = t;
    }
  }
  return best;
}

// The direct definition for angles in [-pi, pi]: the cost of every angle,
// four angles' costs summed side by side (four independent sums, each in
// the angles' order).
std::vector<double> circular_costs_direct(const std::vector<double>& angles) {
  const size_t n = angles.size();
  const double* a = angles.data();
  std::vector<double> costs(n);
  size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const double t0 = a[i], t1 = a[i + 1], t2 = a[i + 2], t3 = a[i + 3];
    double c0 = 0, c1 = 0, c2 = 0, c3 = 0;
    for (size_t k = 0; k < n; ++k) {
      const double u = a[k];
      c0 += abs_wrapped_difference(u, t0);
      c1 += abs_wrapped_difference(u, t1);
      c2 += abs_wrapped_difference(u, t2);
      c3 += abs_wrapped_difference(u, t3);
    }
    costs[i] = c0;
    costs[i + 1] = c1;
    costs[i + 2] = c2;
    costs[i + 3] = c3;
  }
  for (; i < n; ++i) costs[i] = circular_cost(angles, a[i]);
  return costs;
}

}  // namespace

double median_of_least(const std::vector<double>& angles, const std::vector<double>& costs) {
  double least = std::numeric_limits<double>::infinity();
  for (double c : costs) least = std::min(least, c);
  if (!std::isfinite(least)) return 0;
  const double tol = median_tie_tolerance(least);
  double first = 0, second = 0;
  int tied = 0;
  bool distinct = false;
  for (size_t i = 0; i < angles.size(); ++i) {
    if (!(costs[i] <= least + tol)) continue;
    if (tied == 0) first = angles[i];
    if (tied == 1) second = angles[i];
    distinct = distinct || angles[i] != first;
    ++tied;
  }
  if (!distinct) return first;
  // The least cost holds on the arc between the tied angles; their mean
  // direction lies on it unless that arc is the longer one, and then its
  // antipode does. Two tied angles (the even count's two middle ones, the
  // common case) have it without trigonometry, on the shorter arc; two
  // antipodes have none: the first of them.
  double mid = 0;
  if (tied == 2) {
    const double half = 0.5 * wrap_angle(second - first);
    if (!(std::abs(half) < 0.5 * M_PI - 1e-9)) return first;
    mid = wrap_angle(first + half);
  } else {
    double sx = 0, sy = 0;
    for (size_t i = 0; i < angles.size(); ++i)
      if (costs[i] <= least + tol) {
        sx += std::cos(angles[i]);
        sy += std::sin(angles[i]);
      }
    if (!(std::hypot(sx, sy) > 1e-9 * tied)) return first;
    mid = std::atan2(sy, sx);
  }
  if (circular_cost(angles, mid) <= least + tol) return mid;
  const double opposite = wrap_angle(mid + M_PI);
  if (circular_cost(angles, opposite) <= least + tol) return opposite;
  return first;
}

double circular_median(const std::vector<double>& angles) {
  const size_t n = angles.size();
  bool finite = true, in_range = true;
  for (double t : angles) {
    finite = finite && std::isfinite(t);
    in_range = in_range && t >= -M_PI && t <= M_PI;
  }
  if (!finite) return circular_median_any(angles);
  if (!in_range) {
    // The same costs on the wrapped angles.
    std::vector<double> wrapped(angles);
    for (double& t : wrapped) t = wrap_angle(t);
    return circular_median(wrapped);
  }
  // Below this many angles the direct n^2 sums are as fast.
  constexpr size_t kDirectBelow = 160;
  if (n < kDirectBelow) return median_of_least(angles, circular_costs_direct(angles));
  // The same answer in n log n: every cost approximated from the sorted
  // angles' prefix sums (for t, the angles within pi of t add |u - t|, the
  // others 2 pi - |u - t|), and the exact cost (the direct sum, bit for bit)
  // computed only for the angles whose approximation lies within `margin`
  // of the least. Both the approximation and the direct sum are within
  // ~50 n^2 pi eps of the true cost (n terms <= pi, prefix sums <= n pi), so
  // the first angle of least exact cost is among those, and taking the
  // first of least exact cost among them in the input order is the direct
  // loop's choice.
  std::vector<double> s(angles);
  std::sort(s.begin(), s.end());
  std::vector<double> prefix(n + 1, 0.0);  // prefix[i] = s[0] + ... + s[i-1]
  for (size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + s[i];
  const double two_pi = 2 * M_PI, nd = static_cast<double>(n);
  std::vector<double> approx(n);
  double least = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) {
    const double t = angles[i];
    const size_t lo = std::lower_bound(s.begin(), s.end(), t - M_PI) - s.begin();  // first u >= t - pi
    const size_t mid = std::upper_bound(s.begin(), s.end(), t) - s.begin();       // first u > t
    const size_t hi = std::upper_bound(s.begin(), s.end(), t + M_PI) - s.begin();  // first u > t + pi
    const double below = static_cast<double>(lo) * (two_pi - t) + prefix[lo];
    const double near_low = static_cast<double>(mid - lo) * t - (prefix[mid] - prefix[lo]);
    const double near_high = (prefix[hi] - prefix[mid]) - static_cast<double>(hi - mid) * t;
    const double above = static_cast<double>(n - hi) * (two_pi + t) - (prefix[n] - prefix[hi]);
    approx[i] = below + near_low + near_high + above;
    least = std::min(least, approx[i]);
  }
  const double margin = 1e-12 * (nd * nd + 1);  // >> 2 x 50 n^2 pi eps
  // The exact cost of every angle whose approximation may be within the tie
  // tolerance of the least exact cost; the others cannot tie.
  const double reach = least + 2 * margin + median_tie_tolerance(least + margin);
  std::vector<double> costs(n, std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < n; ++i)
    if (approx[i] <= reach) costs[i] = circular_cost(angles, angles[i]);
  return median_of_least(angles, costs);
}

ObserverCheck::ObserverCheck(const FeatureSide& a, const FeatureSide& b, const ObserverParams& params)
    : a_(a), b_(b), params_(params) {
  const Eigen::Index ma = a.observer_distances.cols(), mb = b.observer_distances.cols();
  available_ = params.enabled && ma > 0 && mb > 0 &&
               a.observer_distances.rows() == static_cast<Eigen::Index>(a.features.size()) &&
               b.observer_distances.rows() == static_cast<Eigen::Index>(b.features.size()) &&
               a.observer_bearings.rows() == a.observer_distances.rows() &&
               a.observer_bearings.cols() == ma && b.observer_bearings.rows() == b.observer_distances.rows() &&
               b.observer_bearings.cols() == mb;
  if (!available_) return;
  sum_ = Eigen::MatrixXd::Zero(mb, ma);
  count_ = Eigen::MatrixXi::Zero(mb, ma);
  auto t = std::make_shared<Transposed>();
  t->dist_a = a.observer_distances.transpose();
  t->bear_a = a.observer_bearings.transpose();
  t->bear_b = b.observer_bearings.transpose();
  t_ = std::move(t);
}

void ObserverCheck::add(const FeaturePair& pair) {
  kept_.push_back(pair);
  located_ = false;
  if (!available_) return;
  if (pair.a < 0 || pair.a >= a_.observer_distances.rows() || pair.b < 0 ||
      pair.b >= b_.observer_distances.rows())
    throw Error("observers: pair index out of range");
  const Eigen::Index ma = sum_.cols(), mb = sum_.rows();
  const Eigen::VectorXd u = a_.observer_distances.row(pair.a).transpose();
  const Eigen::VectorXd v = b_.observer_distances.row(pair.b).transpose();
  // (|v - u| is |u - v| bit for bit: IEEE subtraction is antisymmetric.)
  if (u.allFinite() && v.allFinite()) {
    // The common case, vectorized: every term is finite.
    for (Eigen::Index k = 0; k < ma; ++k) sum_.col(k).array() += (v.array() - u[k]).abs();
    ++full_count_;
    return;
  }
  partial_ = true;
  for (Eigen::Index k = 0; k < ma; ++k) {
    if (!std::isfinite(u[k])) continue;
    for (Eigen::Index q = 0; q < mb; ++q) {
      if (!std::isfinite(v[q])) continue;
      sum_(q, k) += std::abs(v[q] - u[k]);
      ++count_(q, k);
    }
  }
}

void ObserverCheck::clear() {
  located_ = false;
  if (available_ && !kept_.empty()) sum_.setZero();
  if (partial_) count_.setZero();  // (count_ changes only on a partial pair)
  kept_.clear();
  for (MedianState& m : median_) m.partner = -1;
  partial_ = false;
  full_count_ = 0;
}

void ObserverCheck::locate() {
  located_ = true;
  const Eigen::Index ma = sum_.cols(), mb = sum_.rows();
  partner_.assign(ma, -1);
  theta_.assign(ma, 0.0);
  if (median_.size() != static_cast<size_t>(ma)) median_.assign(ma, MedianState());
  const int n = static_cast<int>(kept_.size());
  for (Eigen::Index k = 0; k < ma; ++k) {
    double best = std::numeric_limits<double>::infinity();
    int best_q = -1;
    const double* sum = sum_.col(k).data();
    if (!partial_ && full_count_ >= n && full_count_ > 0) {
      // Every count is full_count_: the first q of the least sum / count,
      // found without a division per q. Rounded division is monotone, so the
      // least quotient is min(sum) / count; a sum above min(sum) (1 + 1e-12)
      // has a larger quotient, only those below it need dividing.
      const double c = full_count_;
      double m = sum[0];
      for (Eigen::Index q = 1; q < mb; ++q) m = std::min(m, sum[q]);
      if (m > 1e-250 && std::isfinite(m)) {  // (no denormal quotients)
        const double target = m / c, bound = m * (1 + 1e-12);
        for (Eigen::Index q = 0; q < mb; ++q)
          if (sum[q] <= bound && sum[q] / c == target) {
            best_q = static_cast<int>(q);
            break;
          }
      }
    }
    if (best_q < 0) {
      for (Eigen::Index q = 0; q < mb; ++q) {
        const int count = full_count_ + count_(q, k);
        if (count < n) continue;  // every pair of K must reach both observers
        const double cost = sum[q] / count;
        if (cost < best) {
          best = cost;
          best_q = static_cast<int>(q);
        }
      }
    }
    if (best_q < 0) continue;
    MedianState& st = median_[k];
    if (st.partner != best_q || st.covered > kept_.size()) {
      st.partner = best_q;
      st.covered = 0;
      st.diffs.clear();
      st.costs.clear();
    }
    for (; st.covered < kept_.size(); ++st.covered) {
      const FeaturePair& p = kept_[st.covered];
      const double x = t_->bear_a(k, p.a), y = t_->bear_b(best_q, p.b);
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      const double d = wrap_angle(y - x);
      for (size_t j = 0; j < st.diffs.size(); ++j) st.costs[j] += std::abs(wrap_angle(d - st.diffs[j]));
      st.diffs.push_back(d);
      double cost = 0;
      for (double u : st.diffs) cost += std::abs(wrap_angle(u - d));
      st.costs.push_back(cost);
    }
    if (static_cast<int>(st.diffs.size()) < params_.min_kept) continue;
    partner_[k] = best_q;
    theta_[k] = median_of_least(st.diffs, st.costs);  // circular_median(st.diffs)
  }
}

int ObserverCheck::partner(int k) {
  if (!available_ || static_cast<int>(kept_.size()) < params_.min_kept) return -1;
  if (!located_) locate();
  return partner_.at(k);
}

double ObserverCheck::rotation(int k) {
  if (!available_ || static_cast<int>(kept_.size()) < params_.min_kept) return 0.0;
  if (!located_) locate();
  return theta_.at(k);
}

template <class Stop>
ObserverViews ObserverCheck::count_views(const FeaturePair& cand, Stop stop) {
  ObserverViews v;
  if (!available_ || static_cast<int>(kept_.size()) < params_.min_kept) return v;
  if (!located_) locate();
  const double near = params_.min_distance * a_.scale;
  const double limit = strict() ? params_.strict_residual : params_.max_residual;
  const double* dist = t_->dist_a.col(cand.a).data();
  const double* bear_x = t_->bear_a.col(cand.a).data();
  const double* bear_y = t_->bear_b.col(cand.b).data();
  const int m = static_cast<int>(sum_.cols());
  for (int k = 0; k < m; ++k) {
    const int q = partner_[k];
    if (q < 0) continue;
    if (!(dist[k] >= near)) continue;
    const double x = bear_x[k], y = bear_y[q];
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    if (std::abs(wrap_angle(y - x - theta_[k])) <= limit)
      ++v.good;
    else
      ++v.bad;
    if (stop(v, m - 1 - k)) break;
  }
  return v;
}

ObserverViews ObserverCheck::views(const FeaturePair& cand) {
  return count_views(cand, [](const ObserverViews&, int) { return false; });
}

bool ObserverCheck::strict() const {
  return params_.strict_min_kept > 0 && static_cast<int>(kept_.size()) >= params_.strict_min_kept;
}

bool ObserverCheck::rejects(const FeaturePair& cand) {
  // bad > fraction x views, the views counted only until the observers not
  // yet seen (`rest`, each adding at most one good or one bad view) can no
  // longer change the verdict.
  const double fraction = strict() ? params_.strict_max_bad : params_.max_bad_fraction;
  int verdict = -1;  // -1 open, 0 kept, 1 refused
  const ObserverViews v = count_views(cand, [&](const ObserverViews& seen, int rest) {
    const int n = seen.good + seen.bad;
    // Refused even if every other observer gives a good view.
    if (n >= params_.min_views && seen.bad > fraction * (n + rest) + 1e-6) verdict = 1;
    // Kept even if every other observer gives a bad view, or too few views.
    else if (n + rest < params_.min_views || seen.bad + rest + 1e-6 <= fraction * (n + rest)) verdict = 0;
    return verdict >= 0;
  });
  if (verdict >= 0) return verdict == 1;
  const int n = v.good + v.bad;
  if (n == 0 || n < params_.min_views) return false;
  return v.bad > fraction * n;
}

}  // namespace pfc
