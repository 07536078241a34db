#pragma once
/// @file
/// A fixed pool of worker threads running index-parallel loops.

#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace wbmppi {

/// Runs `body(worker, index)` for every index of a range on `size()` workers. The calling thread is
/// worker 0, so a pool of size 1 starts no thread. Indices are handed out one at a time, so the
/// worker that runs an index is arbitrary: bodies must write only to per-index or per-worker
/// storage. Dispatch takes one mutex and two condition variables and never allocates. A body that
/// throws, on any worker, ends the loop early (no further index is handed out) and ParallelFor
/// rethrows the first exception on the caller once every worker has left the body.
class ThreadPool {
 public:
  /// @param size number of workers including the caller; 0 means
  /// std::thread::hardware_concurrency().
  explicit ThreadPool(int size);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return size_; }

  /// Calls body(worker, i) for i in [0, count) and returns when all calls have finished; rethrows
  /// the first exception a call raised. Not reentrant: call from one thread at a time.
  template <class Body>
  void ParallelFor(int count, Body& body) {
    Run(count, &Trampoline<Body>, &body);
  }

 private:
  using Fn = void (*)(void* ctx, int worker, int index);
  template <class Body>
  static void Trampoline(void* ctx, int worker, int index) {
    (*static_cast<Body*>(ctx))(worker, index);
  }
  void Run(int count, Fn fn, void* ctx);
  void WorkerLoop(int worker);
  void Drain(int worker);  // never throws: the first error goes to error_

  int size_;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable start_cv_;
  std::condition_variable done_cv_;
  long generation_ = 0;  // guarded by mutex_
  int busy_ = 0;         // workers still inside the current job; guarded by mutex_
  bool stop_ = false;    // guarded by mutex_
  Fn fn_ = nullptr;      // set under mutex_ before a generation starts
  void* ctx_ = nullptr;
  int count_ = 0;
  std::atomic<int> next_{0};
  std::exception_ptr error_;  // the current job's first error; guarded by mutex_
};

}  // namespace wbmppi
