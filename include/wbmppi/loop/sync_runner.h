#pragma once
/// @file
/// The synchronous ("slowed") closed loop: the plant waits for the planner (SPEC S6).

#include <atomic>
#include <functional>
#include <memory>

#include "wbmppi/config/run_config.h"
#include "wbmppi/eval/run_log.h"
#include "wbmppi/eval/run_summary.h"
#include "wbmppi/loop/estimation_loop.h"
#include "wbmppi/loop/planning_stack.h"
#include "wbmppi/planner/planner.h"
#include "wbmppi/plant/mujoco_model.h"
#include "wbmppi/plant/mujoco_plant.h"
#include "wbmppi/task/task_program.h"

namespace wbmppi {

/// What a progress callback sees after each control step.
struct Progress {
  double time = 0;         ///< plant time [s]
  int phase = 0;           ///< active goal phase index
  int phases = 0;          ///< number of phases
  double distance = 0;     ///< horizontal distance to the final goal [m]
  double planning_ms = 0;  ///< duration of the last planning iteration [ms]
};
using ProgressFn = std::function<void(const Progress&)>;

/// Builds plant, planner and task from a RunConfig and runs them in lock step: every iteration
/// plans from the state at time t, then advances the plant to t + 1/rate_hz, applying the
/// time-indexed plan at each plant step. With `estimator.enabled` the planner and the goal logic
/// see the StateEstimator's estimate built from SimulatedSensors at every plant step; the plant's
/// truth is used only for scoring. Deterministic for a given config and seed, whatever the thread
/// count or machine speed.
class SyncRunner {
 public:
  /// Loads both models and builds everything; throws ConfigError on any inconsistency.
  explicit SyncRunner(const RunConfig& config);

  /// Runs to duration_s (or a fall, or *stop becoming true). Logs every control step to `log` if
  /// given.
  RunSummary Run(RunLog* log = nullptr, const ProgressFn& progress = nullptr,
                 const std::atomic<bool>* stop = nullptr);

  const mjModel* plant_model() const { return plant_.model(); }
  const mjData* plant_data() const { return plant_.data(); }
  const Planner& planner() const { return *stack_.planner; }
  const TaskProgram& task() const { return *stack_.task; }

 private:
  RunConfig config_;
  MujocoPlant plant_;
  PlanningStack stack_;
  std::unique_ptr<EstimationLoop> estimation_;
  DataPtr cost_data_;  // planner-model copy of the plant state, for the closed-loop cost
};

}  // namespace wbmppi
