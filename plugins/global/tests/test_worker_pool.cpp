// The global recogniser's worker pool: every index once, call after call; the helpers
// really run beside the caller; a throwing call is reported and the pool goes on.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <atomic>
#include <latch>
#include <stdexcept>
#include <vector>

#include "../src/worker_pool.hpp"

using sortcell::global::WorkerPool;

TEST_CASE("every index is worked once, call after call, with 0, 1 and 3 helpers") {
  for (std::size_t helpers : {0, 1, 3}) {
    WorkerPool pool(helpers);
    for (std::size_t n : {0, 1, 2, 7, 100}) {
      for (int call = 0; call < 20; ++call) {
        std::vector<std::atomic<int>> seen(n);
        pool.for_each_index(n, [&](std::size_t i) { seen[i].fetch_add(1); });
        for (std::size_t i = 0; i < n; ++i) REQUIRE(seen[i].load() == 1);
      }
    }
  }
}

TEST_CASE("with a helper, two indices are worked at the same time") {
  // Each call waits for the other to begin: on one thread this would never return
  // (CTest's timeout would fail it).
  WorkerPool pool(1);
  for (int call = 0; call < 50; ++call) {
    std::latch both(2);
    std::atomic<int> met{0};
    pool.for_each_index(2, [&](std::size_t) {
      both.arrive_and_wait();
      met.fetch_add(1);
    });
    CHECK(met.load() == 2);
  }
}

TEST_CASE("the first exception is rethrown to the caller, and the pool still works") {
  WorkerPool pool(1);
  CHECK_THROWS_WITH_AS(pool.for_each_index(50,
                                           [](std::size_t i) {
                                             if (i == 3) throw std::runtime_error("index 3");
                                           }),
                       "index 3", std::runtime_error);
  std::atomic<int> after{0};
  pool.for_each_index(10, [&](std::size_t) { after.fetch_add(1); });
  CHECK(after.load() == 10);
}
