#pragma once
/// @file
/// Paces a loop at a fixed period on the steady clock, the way the planner threads run.

#include <chrono>
#include <thread>

namespace wbmppi {

/// Wait() sleeps until the next multiple of the period after the previous deadline; if that
/// deadline has already passed (an overrun), it returns true at once and restarts from now, so a
/// slow iteration never makes the loop race to catch up.
class Pacer {
 public:
  using Clock = std::chrono::steady_clock;
  explicit Pacer(double period_s)
      : period_(
            std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s))),
        next_(Clock::now()) {}

  /// Returns true if the period was overrun.
  bool Wait() {
    next_ += period_;
    const Clock::time_point now = Clock::now();
    if (now > next_) {
      next_ = now;
      return true;
    }
    std::this_thread::sleep_until(next_);
    return false;
  }
  /// Restarts the schedule from now (e.g. after an idle spell).
  void Reset() { next_ = Clock::now(); }

 private:
  Clock::duration period_;
  Clock::time_point next_;
};

}  // namespace wbmppi
