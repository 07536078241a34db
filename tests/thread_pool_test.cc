#include "wbmppi/planner/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <stdexcept>
#include <string>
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

TEST(ThreadPoolTest, AThrowingBodyOnAWorkerIsRethrownOnTheCaller) {
  // Index 5 throws on whichever worker draws it (a helper thread for most draws: the caller is
  // one of 3). The caller gets the exception once every worker has left the body; the pool then
  // runs the next job normally.
  ThreadPool pool(3);
  std::atomic<int> calls{0};
  auto throwing = [&](int, int i) {
    calls.fetch_add(1);
    std::this_thread::sleep_for(std::chrono::microseconds(200));  // spread indices over workers
    if (i == 5) throw std::runtime_error("sample 5 failed");
  };
  std::string message;
  WithinDeadline("throwing ParallelFor", [&] {
    try {
      pool.ParallelFor(1000, throwing);
    } catch (const std::runtime_error& e) {
      message = e.what();
    }
  });
  EXPECT_EQ(message, "sample 5 failed");
  EXPECT_LT(calls.load(), 1000);  // the loop ended early: no index is handed out after the throw
  std::vector<std::atomic<int>> hits(50);
  auto body = [&](int, int i) { hits[i].fetch_add(1); };
  WithinDeadline("ParallelFor after a throw", [&] { pool.ParallelFor(50, body); });
  for (auto& h : hits) EXPECT_EQ(h.load(), 1);
}

TEST(ThreadPoolDeathTest, AWorkerErrorExitsWithTheInternalErrorCodeNotStdTerminate) {
  // What the wbmppi command does with an error that is neither a config nor an I/O error: exit 1
  // with "internal error". Before pool tasks captured their errors, this child died of SIGABRT
  // (std::terminate on the worker thread).
  auto child = [] {
    ThreadPool pool(2);
    auto body = [](int worker, int) {
      if (worker == 1) throw std::runtime_error("a worker failed");
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    };
    try {
      for (int k = 0; k < 100; ++k) pool.ParallelFor(64, body);  // some job reaches worker 1
      std::fprintf(stderr, "worker 1 never ran\n");
      std::exit(0);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "internal error: %s\n", e.what());
      std::exit(1);
    }
  };
  EXPECT_EXIT(child(), ::testing::ExitedWithCode(1), "internal error: a worker failed");
}

}  // namespace
}  // namespace wbmppi
