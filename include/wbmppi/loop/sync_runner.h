#pragma once
/// @file
/// The synchronous ("slowed") closed loop: the plant waits for the planner. A front end of the
/// loop core (closed_loop.h) in lock step.

#include <atomic>

#include "wbmppi/config/run_config.h"
#include "wbmppi/eval/run_log.h"
#include "wbmppi/eval/run_summary.h"
#include "wbmppi/loop/closed_loop.h"
#include "wbmppi/planner/planner.h"
#include "wbmppi/task/task_program.h"

namespace wbmppi {

/// Builds plant, planner and task from a RunConfig and runs them in lock step: every iteration
/// plans from the state at time t, then advances the plant to t + 1/rate_hz, applying the
/// time-indexed plan at each plant step. With `estimator.enabled` the planner and the goal logic
/// see the StateEstimator's estimate built from SimulatedSensors at every plant step; the plant's
/// truth is used only for scoring. Deterministic for a given config and seed, whatever the thread
/// count or machine speed.
class SyncRunner {
 public:
  /// Loads both models and builds everything; throws ConfigError on any inconsistency.
  explicit SyncRunner(const RunConfig& config) : loop_(config, LoopSettings{}) {}

  /// Runs to duration_s (or a fall, or *stop becoming true). Logs every control step to `log` if
  /// given.
  RunSummary Run(RunLog* log = nullptr, const ProgressFn& progress = nullptr,
                 const std::atomic<bool>* stop = nullptr) {
    return loop_.Run(log, progress, stop);
  }

  const mjModel* plant_model() const { return loop_.plant().model(); }
  const mjData* plant_data() const { return loop_.plant().data(); }
  const Planner& planner() const { return *loop_.stack().planner; }
  const TaskProgram& task() const { return *loop_.stack().task; }

 private:
  ClosedLoop loop_;
};

}  // namespace wbmppi
