#pragma once
// Work split over threads with a fixed assignment (item i on thread
// i mod threads), so that a result never depends on the thread count.
// The one scheduler of pfc: a queue of tasks taken in turn (an atomic
// counter) measured no faster on pfc-evaluate's work (docs/MEASURED.md).
#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace pfc {

// `requested` > 0 as given, else all cores; at most `items` (at least 1).
inline int worker_threads(int requested, std::size_t items) {
  const int all = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int n = requested > 0 ? requested : all;
  return static_cast<int>(std::max<std::size_t>(1, std::min<std::size_t>(static_cast<std::size_t>(n), items)));
}

// body(t) for t = 0 .. threads - 1, t = 0 on the calling thread; the first
// exception, by thread order, is rethrown on the caller's thread.
template <class Body>
void run_threads(int threads, Body body) {
  if (threads <= 1) {
    body(0);
    return;
  }
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  std::vector<std::thread> pool;
  auto guarded = [&](int t) {
    try {
      body(t);
    } catch (...) {
      errors[static_cast<std::size_t>(t)] = std::current_exception();
    }
  };
  for (int t = 1; t < threads; ++t) pool.emplace_back(guarded, t);
  guarded(0);
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

// item(i) for i = 0 .. n - 1; thread t takes i = t, t + threads, ... in
// increasing order and stops at its first exception. The exception of the
// lowest failing i is rethrown, the one a single thread meets first, so the
// error too does not depend on the thread count.
template <class Item>
void parallel_strided(std::size_t n, int threads, Item item) {
  const std::size_t step = static_cast<std::size_t>(std::max(1, threads));
  std::vector<std::size_t> failed_at(step, n);  // per thread: its first failing item, n if none
  std::vector<std::exception_ptr> errors(step);
  run_threads(threads, [&](int t) {
    const std::size_t first = static_cast<std::size_t>(t);
    for (std::size_t i = first; i < n; i += step) {
      try {
        item(i);
      } catch (...) {
        failed_at[first] = i;
        errors[first] = std::current_exception();
        return;
      }
    }
  });
  const auto lowest = std::min_element(failed_at.begin(), failed_at.end());
  if (*lowest < n) std::rethrow_exception(errors[static_cast<std::size_t>(lowest - failed_at.begin())]);
}

}  // namespace pfc
