#include "wbmppi/planner/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <vector>

namespace wbmppi {
namespace {

TEST(ThreadPoolTest, EveryIndexRunsExactlyOnce) {
  for (int size : {1, 2, 4}) {
    ThreadPool pool(size);
    EXPECT_EQ(pool.size(), size);
    for (int round = 0; round < 50; ++round) {
      std::vector<std::atomic<int>> hits(97);
      auto body = [&](int worker, int i) {
        EXPECT_GE(worker, 0);
        EXPECT_LT(worker, size);
        hits[i].fetch_add(1);
      };
      pool.ParallelFor(97, body);
      for (auto& h : hits) EXPECT_EQ(h.load(), 1);
    }
  }
}

TEST(ThreadPoolTest, ZeroCountAndZeroSize) {
  ThreadPool pool(0);  // all cores
  EXPECT_GE(pool.size(), 1);
  int calls = 0;
  auto body = [&](int, int) { ++calls; };
  pool.ParallelFor(0, body);
  EXPECT_EQ(calls, 0);
}

TEST(ThreadPoolTest, WorkersRunConcurrently) {
  // Two bodies that each wait for the other can only both finish if two workers run at once.
  ThreadPool pool(2);
  std::atomic<int> arrived{0};
  auto body = [&](int, int) {
    arrived.fetch_add(1);
    while (arrived.load() < 2) {
    }
  };
  pool.ParallelFor(2, body);
  EXPECT_EQ(arrived.load(), 2);
}

}  // namespace
}  // namespace wbmppi
