#include "wbmppi/planner/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <thread>
#include <vector>

namespace wbmppi {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kDeadline = std::chrono::seconds(20);  // far above any correct run (milliseconds)

// Runs `fn` on its own thread; if it has not returned by the deadline (a deadlocked pool), reports
// the failure and ends the test program, instead of hanging until ctest's timeout.
template <class Fn>
void WithinDeadline(const char* what, Fn fn) {
  std::promise<void> done;
  std::future<void> finished = done.get_future();
  std::thread([&fn, &done] {
    fn();
    done.set_value();
  }).detach();
  if (finished.wait_for(kDeadline) == std::future_status::ready) return;
  std::fprintf(stderr, "FAILED: %s did not finish within %lld s (deadlock?)\n", what,
               static_cast<long long>(kDeadline.count()));
  std::fflush(stderr);
  std::_Exit(1);
}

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
      WithinDeadline("ParallelFor", [&] { pool.ParallelFor(97, body); });
      for (auto& h : hits) EXPECT_EQ(h.load(), 1);
    }
  }
}

TEST(ThreadPoolTest, ZeroCountAndZeroSize) {
  ThreadPool pool(0);  // all cores
  EXPECT_GE(pool.size(), 1);
  int calls = 0;
  auto body = [&](int, int) { ++calls; };
  WithinDeadline("ParallelFor(0)", [&] { pool.ParallelFor(0, body); });
  EXPECT_EQ(calls, 0);
}

TEST(ThreadPoolTest, WorkersRunConcurrently) {
  // Two bodies that each wait for the other can only both finish if two workers run at once.
  ThreadPool pool(2);
  std::atomic<int> arrived{0};
  auto body = [&](int, int) {
    arrived.fetch_add(1);
    const auto give_up = Clock::now() + kDeadline;
    while (arrived.load() < 2 && Clock::now() < give_up) std::this_thread::yield();
  };
  WithinDeadline("ParallelFor(2)", [&] { pool.ParallelFor(2, body); });
  EXPECT_EQ(arrived.load(), 2);
}

}  // namespace
}  // namespace wbmppi
