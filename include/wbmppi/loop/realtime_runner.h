#pragma once
/// @file
/// The real-time closed loop: the planner plans continuously while the plant runs on the wall
/// clock. A front end of the loop core (closed_loop.h) on the wall clock.

#include <atomic>

#include "wbmppi/config/run_config.h"
#include "wbmppi/eval/run_log.h"
#include "wbmppi/eval/run_summary.h"
#include "wbmppi/loop/closed_loop.h"

namespace wbmppi {

/// Two threads, as on hardware:
/// - the plant thread (the caller) steps the plant every plant timestep of wall-clock time,
///   applying the newest plan, and publishes the state each step, and
/// - the planner thread takes the newest state, advances the goal phases, runs one iteration,
///   publishes the plan, and starts the next iteration at the next multiple of 1/rate_hz (at once
///   if it overran).
/// Plans and states cross between the threads through TripleBuffers: lock-free, never blocking the
/// plant. With estimator.enabled the plant thread runs sensors and EKF after every plant step and
/// the planner plans from the estimate. Results depend on the machine's speed: use SyncRunner for
/// reproducible runs.
class RealtimeRunner {
 public:
  explicit RealtimeRunner(const RunConfig& config)
      : loop_(config, LoopSettings{LoopClock::kWallClock}) {}

  /// Runs duration_s of plant time on the wall clock (or until a fall or *stop). Logs one row per
  /// 1/rate_hz.
  RunSummary Run(RunLog* log = nullptr, const ProgressFn& progress = nullptr,
                 const std::atomic<bool>* stop = nullptr) {
    return loop_.Run(log, progress, stop);
  }

  const mjModel* plant_model() const { return loop_.plant().model(); }
  int threads() const { return loop_.stack().planner->threads(); }

 private:
  ClosedLoop loop_;
};

}  // namespace wbmppi
