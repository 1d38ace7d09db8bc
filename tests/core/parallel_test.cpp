// Tests of common/core/parallel.h: every item once, on the thread the fixed
// assignment names, and the same error whatever the thread count.
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

#include "core/parallel.h"

TEST_CASE("parallel: parallel_strided runs each item once, item i on thread i mod threads", "[parallel]") {
  for (int threads : {1, 2, 3, 7}) {
    const std::size_t n = 50;
    std::vector<int> runs(n, 0);
    std::vector<std::thread::id> on(n);
    pfc::parallel_strided(n, threads, [&](std::size_t i) {
      ++runs[i];
      on[i] = std::this_thread::get_id();
    });
    for (std::size_t i = 0; i < n; ++i) {
      CHECK(runs[i] == 1);
      // Items of one residue class share a thread; neighbours do not (threads > 1).
      if (i >= static_cast<std::size_t>(threads)) CHECK(on[i] == on[i - threads]);
      if (threads > 1 && i > 0) CHECK(on[i] != on[i - 1]);
    }
  }
}

TEST_CASE("parallel: parallel_strided rethrows the lowest failing item's error on any thread count",
          "[parallel]") {
  // Items 9 and 14 fail, item 9 slowly: on 2, 3 or 8 threads they are on
  // different threads (1 and 0, 0 and 2, 1 and 6) and item 14 fails first in
  // time, on 2 threads on the lower thread too. The error is item 9's always.
  for (int threads : {1, 2, 3, 5, 8}) {
    std::atomic<int> ran_after_14{0};
    try {
      pfc::parallel_strided(30, threads, [&](std::size_t i) {
        if (i == 9) {
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
          throw std::runtime_error("item 9");
        }
        if (i == 14) throw std::runtime_error("item 14");
        if (i > 14) ++ran_after_14;
      });
      FAIL("no exception");
    } catch (const std::runtime_error& e) {
      CHECK(std::string(e.what()) == "item 9");
    }
    if (threads == 1) CHECK(ran_after_14 == 0);  // one thread stops at its first error
  }
}

TEST_CASE("parallel: worker_threads is at least 1 and at most the item count", "[parallel]") {
  CHECK(pfc::worker_threads(4, 2) == 2);
  CHECK(pfc::worker_threads(4, 0) == 1);
  CHECK(pfc::worker_threads(3, 100) == 3);
  CHECK(pfc::worker_threads(0, 1) == 1);
}
