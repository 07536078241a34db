#pragma once
/// @file
/// The plant's clock in the wall-clock loops (real-time runner, live session, simulated robot
/// node): plant step k is due k * dt seconds of wall time after Start(), a real-time factor of 1.
/// The synchronous runner needs none: it steps the plant in lock step with the planner.

#include <atomic>
#include <chrono>
#include <limits>
#include <thread>

namespace wbmppi {

/// Start() and WaitForStep() belong to the plant's thread; Elapsed() may be read from any thread.
class WallClock {
 public:
  using Clock = std::chrono::steady_clock;

  /// @param dt_s plant time step [s].
  /// @param max_lag_s a step found due more than this long ago [s] moves the schedule's origin
  ///        forward to now, so a loop that stalled (a paused viewer, a slow frame) does not race
  ///        to catch up; infinite (the default) keeps every step at its due time.
  explicit WallClock(double dt_s, double max_lag_s = std::numeric_limits<double>::infinity())
      : dt_(dt_s), max_lag_(max_lag_s), origin_(Clock::now().time_since_epoch().count()) {}

  /// Restarts the schedule: step 0 is due now.
  void Start() { origin_ = Clock::now().time_since_epoch().count(); }

  /// Sleeps until plant step `step` is due.
  void WaitForStep(long step) {
    Clock::time_point due = Due(step);
    const Clock::time_point now = Clock::now();
    if (now > due && std::chrono::duration<double>(now - due).count() > max_lag_) {
      origin_ += (now - due).count();
      due = now;
    }
    std::this_thread::sleep_until(due);
  }

  /// Wall time since Start() [s].
  double Elapsed() const { return std::chrono::duration<double>(Clock::now() - Origin()).count(); }

 private:
  Clock::time_point Origin() const { return Clock::time_point(Clock::duration(origin_.load())); }
  Clock::time_point Due(long step) const {
    return Origin() +
           std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(step * dt_));
  }

  double dt_;
  double max_lag_;
  std::atomic<Clock::rep> origin_;  // step 0's due time, in ticks of Clock
};

}  // namespace wbmppi
