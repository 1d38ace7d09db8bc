// Tests of common/matching/orientation_observers.h on a synthetic planar world: the
// features and observers are points of the plane, distances are Euclidean
// and bearings are the directions of the straight lines, in frames turned by
// an arbitrary angle at each observer.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "matching/orientation_observers.h"

namespace {

struct World {
  std::vector<Eigen::Vector2d> features, observers;
};

World random_world(int n_features, int n_observers, std::mt19937& rng) {
  std::uniform_real_distribution<double> uni(-10.0, 10.0);
  World w;
  for (int i = 0; i < n_features; ++i) w.features.emplace_back(uni(rng), uni(rng));
  for (int k = 0; k < n_observers; ++k) w.observers.emplace_back(uni(rng), uni(rng));
  return w;
}

// The side seen in `w`, observer k's frame turned by turn[k] and the
// observers listed in the order `order` (observer q of the side = order[q] of w).
pfc::FeatureSide side_of(const World& w, const std::vector<double>& turn, const std::vector<int>& order) {
  pfc::FeatureSide s;
  const int n = static_cast<int>(w.features.size()), m = static_cast<int>(order.size());
  s.features.resize(n);
  s.scale = 20;
  s.observer_distances.resize(n, m);
  s.observer_bearings.resize(n, m);
  for (int i = 0; i < n; ++i)
    for (int q = 0; q < m; ++q) {
      const Eigen::Vector2d d = w.features[i] - w.observers[order[q]];
      s.observer_distances(i, q) = d.norm();
      s.observer_bearings(i, q) = pfc::wrap_angle(std::atan2(d.y(), d.x()) - turn[order[q]]);
    }
  return s;
}

}  // namespace

TEST_CASE("observers: wrapped angles and the circular median", "[observers]") {
  CHECK(pfc::wrap_angle(0.5) == Approx(0.5));
  CHECK(pfc::wrap_angle(2 * M_PI + 0.5) == Approx(0.5));
  CHECK(pfc::wrap_angle(-2 * M_PI - 0.5) == Approx(-0.5));
  CHECK(pfc::wrap_angle(3 * M_PI / 2) == Approx(-M_PI / 2));
  // Around the cut at pi: the median of {3.0, -3.0, 3.1} is 3.1 (nearest to both others).
  CHECK(pfc::circular_median({3.0, -3.0, 3.1}) == Approx(3.1));
  CHECK(pfc::circular_median({0.1, 0.2, 2.5}) == Approx(0.2));
  CHECK(pfc::circular_median({}) == 0);
}

namespace {

// The definition of the circular median, summed directly (n^2): the angles
// of least cost within the tie tolerance; one of them if they are all equal,
// else their mean direction if it is of least cost, else its antipode if
// that is, else the first of them.
double direct_circular_median(const std::vector<double>& angles) {
  std::vector<double> cost;
  for (double t : angles) {
    double c = 0;
    for (double u : angles) c += std::abs(pfc::wrap_angle(u - t));
    cost.push_back(c);
  }
  if (angles.empty()) return 0;
  const double least = *std::min_element(cost.begin(), cost.end());
  const double tol = pfc::median_tie_tolerance(least);
  std::vector<double> tied;
  for (size_t i = 0; i < angles.size(); ++i)
    if (cost[i] <= least + tol) tied.push_back(angles[i]);
  if (std::all_of(tied.begin(), tied.end(), [&](double t) { return t == tied[0]; })) return tied[0];
  double sx = 0, sy = 0;
  for (double t : tied) {
    sx += std::cos(t);
    sy += std::sin(t);
  }
  if (!(std::hypot(sx, sy) > 1e-9 * static_cast<double>(tied.size()))) return tied[0];
  auto cost_of = [&](double t) {
    double c = 0;
    for (double u : angles) c += std::abs(pfc::wrap_angle(u - t));
    return c;
  };
  const double mid = std::atan2(sy, sx);
  if (cost_of(mid) <= least + tol) return mid;
  const double opposite = pfc::wrap_angle(mid + M_PI);
  if (cost_of(opposite) <= least + tol) return opposite;
  return tied[0];
}

}  // namespace

TEST_CASE("observers: the circular median is the direct sum's choice, bit for bit", "[observers]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> any(-M_PI, M_PI), near(-0.3, 0.3);
  std::uniform_int_distribution<int> size(1, 400);
  int checked = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = size(rng);
    std::vector<double> angles;
    const int kind = trial % 6;
    for (int i = 0; i < n; ++i) {
      double x = kind == 0 ? any(rng) : pfc::wrap_angle(2.9 + near(rng));  // spread, or across the cut at pi
      if (kind == 2) x = std::round(x * 4) / 4;                              // many exact repeats (ties)
      if (kind == 3) x = (i % 2 ? 1.0 : -1.0) * (M_PI / 2);                  // two antipodes, equal costs
      if (kind == 4 && i % 3 == 0) x = M_PI;                                 // the cut itself
      if (kind == 5) x = (i % 4) * (M_PI / 2) - M_PI + (i % 4 == 0 ? 0 : 0); // four equal points: -pi..pi/2
      angles.push_back(x);
    }
    const double fast = pfc::circular_median(angles), direct = direct_circular_median(angles);
    // The same choice; the mean of tied angles to the rounding of a sum.
    CHECK(std::abs(pfc::wrap_angle(fast - direct)) <= 1e-12);
    ++checked;
  }
  CHECK(checked == 3000);
}

TEST_CASE("observers: a tie in the circular median does not depend on rounding", "[observers]") {
  // An even count: every angle between the two middle ones has the least
  // cost, and the median is their midpoint (the first of them before, which
  // a perturbation of the last bit could turn into the second).
  CHECK(pfc::circular_median({0.1, 0.2, 0.5, 0.9}) == Approx(0.35).margin(1e-12));
  CHECK(pfc::circular_median({0.9, 0.5, 0.2, 0.1}) == Approx(0.35).margin(1e-12));
  // Across the cut at pi: the middle two are 3.0 and -3.0, their midpoint pi.
  CHECK(std::abs(pfc::wrap_angle(pfc::circular_median({2.8, 3.0, -3.0, -2.9}) - M_PI)) < 1e-12);
  // Two antipodes tie with no mean direction: the first.
  CHECK(pfc::circular_median({M_PI / 2, -M_PI / 2}) == M_PI / 2);
  // Perturbed at 1e-12 in every angle, in either order, the median moves by
  // about as much, never to the other middle angle.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> any(-M_PI, M_PI), tiny(-1e-12, 1e-12);
  double worst = 0;
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<double> angles(2 + 2 * (trial % 20));
    for (double& x : angles) x = any(rng) * 0.5;
    std::vector<double> moved = angles;
    for (double& x : moved) x += tiny(rng);
    std::reverse(moved.begin(), moved.end());
    worst = std::max(worst, std::abs(pfc::wrap_angle(pfc::circular_median(angles) - pfc::circular_median(moved))));
  }
  CHECK(worst < 1e-9);
}

TEST_CASE("observers: the circular median outside [-pi, pi]", "[observers]") {
  // Finite angles count wrapped.
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> any(-M_PI, M_PI);
  std::vector<double> wide, wrapped;
  for (int i = 0; i < 41; ++i) {
    wide.push_back(any(rng) * 3);
    wrapped.push_back(pfc::wrap_angle(wide.back()));
  }
  CHECK(pfc::circular_median(wide) == pfc::circular_median(wrapped));
  CHECK(std::abs(pfc::wrap_angle(pfc::circular_median(wide) - direct_circular_median(wide))) <= 1e-12);
}

TEST_CASE("observers: located by trilateration, true pairs seen right, mirrored pairs refused", "[observers]") {
  std::mt19937 rng(7);
  const int n = 12, m = 40;
  const World w = random_world(n, m, rng);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::vector<double> turn_a(m), turn_b(m);
  for (int k = 0; k < m; ++k) {
    turn_a[k] = angle(rng);
    turn_b[k] = angle(rng);
  }
  std::vector<int> identity(m), shuffled(m);
  for (int k = 0; k < m; ++k) identity[k] = shuffled[k] = k;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  const pfc::FeatureSide a = side_of(w, turn_a, identity);
  // S~: the same world, another order of the observers and other frames; and
  // feature n-1 replaced by its mirror image across the line x = 0 (x, y) -> (-x, y)
  // seen as a second copy: index n is the mirror of feature 0.
  World wb = w;
  wb.features.push_back(Eigen::Vector2d(-w.features[0].x(), w.features[0].y()));
  const pfc::FeatureSide b = side_of(wb, turn_b, shuffled);

  pfc::ObserverParams params;
  params.min_distance = 0;
  pfc::ObserverCheck check(a, b, params);
  REQUIRE(check.available());
  // Fewer pairs than min_kept: no views.
  for (int i = 1; i < params.min_kept; ++i) check.add({i, i});
  CHECK(check.views({0, 0}).good == 0);
  CHECK(check.views({0, 0}).bad == 0);
  for (int i = params.min_kept; i < n; ++i) check.add({i, i});
  // Each observer of S is found at its place in S~'s order, with the rotation
  // between the two frames.
  for (int k = 0; k < m; ++k) {
    REQUIRE(check.partner(k) >= 0);
    CHECK(shuffled[check.partner(k)] == k);
    CHECK(std::abs(pfc::wrap_angle(check.rotation(k) - (turn_a[k] - turn_b[k]))) < 1e-9);
  }
  const pfc::ObserverViews right = check.views({0, 0});
  CHECK(right.bad == 0);
  CHECK(right.good == m);
  CHECK_FALSE(check.rejects({0, 0}));
  // The mirror image of feature 0 is seen at the wrong angle from most observers.
  const pfc::ObserverViews mirrored = check.views({0, n});
  CHECK(mirrored.good + mirrored.bad == m);
  CHECK(mirrored.bad > params.max_bad_fraction * m);
  CHECK(check.rejects({0, n}));
  // Views nearer than min_distance * scale are skipped.
  params.min_distance = 100;
  pfc::ObserverCheck far(a, b, params);
  for (int i = 1; i < n; ++i) far.add({i, i});
  CHECK(far.views({0, n}).good + far.views({0, n}).bad == 0);
  CHECK_FALSE(far.rejects({0, n}));
}

TEST_CASE("observers: unavailable without observers or when disabled", "[observers]") {
  std::mt19937 rng(3);
  const World w = random_world(5, 6, rng);
  std::vector<double> turn(6, 0.0);
  std::vector<int> order = {0, 1, 2, 3, 4, 5};
  const pfc::FeatureSide a = side_of(w, turn, order);
  pfc::FeatureSide none;
  none.features.resize(5);
  pfc::ObserverParams params;
  CHECK_FALSE(pfc::ObserverCheck(a, none, params).available());
  params.enabled = false;
  pfc::ObserverCheck off(a, a, params);
  CHECK_FALSE(off.available());
  for (int i = 0; i < 5; ++i) off.add({i, i});
  CHECK_FALSE(off.rejects({0, 1}));
}

TEST_CASE("observers: two levels, a lenient residual while K is small, a strict one once it is large",
          "[observers]") {
  std::mt19937 rng(11);
  const int n = 24, m = 40;
  const World w = random_world(n, m, rng);
  std::vector<double> turn(m, 0.0);
  std::vector<int> order(m);
  for (int k = 0; k < m; ++k) order[k] = k;
  const pfc::FeatureSide a = side_of(w, turn, order);
  // S~: the same, and one more point (index n) at feature 0's distances but
  // seen 0.75 rad off from every observer: between the two residuals.
  pfc::FeatureSide b = a;
  b.features.resize(n + 1);
  b.observer_distances.conservativeResize(n + 1, m);
  b.observer_bearings.conservativeResize(n + 1, m);
  b.observer_distances.row(n) = a.observer_distances.row(0);
  for (int k = 0; k < m; ++k) b.observer_bearings(n, k) = pfc::wrap_angle(a.observer_bearings(0, k) + 0.75);

  pfc::ObserverParams params;
  params.min_distance = 0;
  REQUIRE(params.max_residual > 0.75);
  REQUIRE(params.strict_residual < 0.75);
  params.strict_min_kept = 20;
  pfc::ObserverCheck check(a, b, params);
  for (int i = 1; i < params.strict_min_kept; ++i) check.add({i, i});  // K = 19
  CHECK_FALSE(check.strict());
  CHECK(check.views({0, n}).bad == 0);
  CHECK_FALSE(check.rejects({0, n}));
  check.add({params.strict_min_kept, params.strict_min_kept});  // K = 20
  CHECK(check.strict());
  CHECK(check.views({0, n}).bad == m);
  CHECK(check.rejects({0, n}));
  CHECK(check.views({0, 0}).bad == 0);
  CHECK_FALSE(check.rejects({0, 0}));
  // strict_min_kept 0: never strict.
  params.strict_min_kept = 0;
  pfc::ObserverCheck lenient(a, b, params);
  for (int i = 1; i < n; ++i) lenient.add({i, i});
  CHECK_FALSE(lenient.strict());
  CHECK_FALSE(lenient.rejects({0, n}));
}

TEST_CASE("observers: the partner is the first observer of S~ with the least mean difference, ties included",
          "[observers]") {
  std::mt19937 rng(5);
  const int n = 10, m = 24;
  const World w = random_world(n, m, rng);
  std::vector<double> turn(m, 0.0);
  std::vector<int> identity(m), twice;
  for (int k = 0; k < m; ++k) identity[k] = k;
  // S~ lists every observer twice (exact ties) and in another order.
  for (int k = m - 1; k >= 0; --k) twice.push_back(k);
  for (int k = 0; k < m; ++k) twice.push_back(k);
  const pfc::FeatureSide a = side_of(w, turn, identity);
  pfc::FeatureSide b = side_of(w, turn, twice);
  // Perturb a few of S~'s distances so that the least cost is not always exact.
  std::uniform_real_distribution<double> tiny(-1e-3, 1e-3);
  for (int i = 0; i < n; ++i) b.observer_distances(i, 3) += tiny(rng);
  pfc::ObserverParams params;
  pfc::ObserverCheck check(a, b, params);
  std::vector<pfc::FeaturePair> kept;
  for (int i = 0; i < n; ++i) {
    check.add({i, i});
    kept.push_back({i, i});
    if (static_cast<int>(kept.size()) < params.min_kept) continue;
    const pfc::ObserverCheck copy = check;  // a copy locates the same way
    for (int k = 0; k < m; ++k) {
      // The reference: sums in the order the pairs came, first least quotient.
      double best = std::numeric_limits<double>::infinity();
      int best_q = -1;
      for (int q = 0; q < 2 * m; ++q) {
        double sum = 0;
        for (const auto& p : kept) sum += std::abs(a.observer_distances(p.a, k) - b.observer_distances(p.b, q));
        const double cost = sum / static_cast<double>(kept.size());
        if (cost < best) {
          best = cost;
          best_q = q;
        }
      }
      CHECK(check.partner(k) == best_q);
      pfc::ObserverCheck c2 = copy;
      CHECK(c2.partner(k) == best_q);
    }
  }
}

TEST_CASE("observers: the rotations of a growing K are the circular medians of their differences, bit for bit",
          "[observers]") {
  // Noisy bearings (partners and medians move as K grows), a check located
  // after every added pair, emptied and grown again: each rotation must be
  // circular_median of that observer's differences over the whole K.
  std::mt19937 rng(5);
  const int n = 40, m = 30;
  const World w = random_world(n, m, rng);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), noise(-0.6, 0.6);
  std::vector<double> turn_a(m), turn_b(m);
  for (int k = 0; k < m; ++k) {
    turn_a[k] = angle(rng);
    turn_b[k] = angle(rng);
  }
  std::vector<int> identity(m);
  for (int k = 0; k < m; ++k) identity[k] = k;
  const pfc::FeatureSide a = side_of(w, turn_a, identity);
  pfc::FeatureSide b = side_of(w, turn_b, identity);
  for (int i = 0; i < n; ++i)
    for (int q = 0; q < m; ++q) {
      b.observer_bearings(i, q) = pfc::wrap_angle(b.observer_bearings(i, q) + noise(rng));
      b.observer_distances(i, q) *= 1 + 0.3 * noise(rng);
    }
  b.observer_bearings(3, 2) = std::numeric_limits<double>::quiet_NaN();  // a bearing left out
  pfc::ObserverParams params;
  pfc::ObserverCheck check(a, b, params);
  REQUIRE(check.available());
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  int compared = 0;
  for (int round = 0; round < 2; ++round) {
    std::shuffle(order.begin(), order.end(), rng);
    check.clear();
    std::vector<pfc::FeaturePair> kept;
    for (int i : order) {
      check.add({i, i});
      kept.push_back({i, i});
      if (static_cast<int>(kept.size()) < params.min_kept) continue;
      for (int k = 0; k < m; ++k) {
        const int q = check.partner(k);
        if (q < 0) continue;
        std::vector<double> diffs;
        for (const pfc::FeaturePair& p : kept) {
          const double x = a.observer_bearings(p.a, k), y = b.observer_bearings(p.b, q);
          if (std::isfinite(x) && std::isfinite(y)) diffs.push_back(pfc::wrap_angle(y - x));
        }
        const double want = pfc::circular_median(diffs), got = check.rotation(k);
        CHECK(std::memcmp(&want, &got, sizeof want) == 0);
        ++compared;
      }
    }
  }
  CHECK(compared > 1000);
}
