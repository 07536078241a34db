#pragma once
/// @file
/// The loop core: the plant side of every closed loop, written once. Each front end composes it
/// from its parts: the clock and the command (its own planner, inline or on a PlannerThread, in
/// ClosedLoop; a controller over a transport in SimRobotNode), what a control tick does and what
/// a plant step does. The core owns the schedule of control ticks, the monitor's turn (fall,
/// goal), progress, the end of the run, the stop request and the log's rows.

#include <array>
#include <atomic>
#include <functional>

#include "wbmppi/eval/run_log.h"
#include "wbmppi/eval/run_monitor.h"
#include "wbmppi/plant/simulated_plant.h"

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

/// What the command in force reports to the monitor.
struct CommandStatus {
  int phase = 0;           ///< active goal phase
  int completed = 0;       ///< goal phases completed
  double planning_ms = 0;  ///< the last planning iteration [ms] (0: not known here)
  /// The final goal the run is scored at, when the command side moves it (a goal sent to a
  /// controller); nullptr: the task's, fixed.
  const std::array<double, 2>* final_goal = nullptr;
};

/// A front end's parts, each called on the loop's thread.
struct PlantLoopParts {
  /// Before plant step `pass` (0, 1, ...): the clock (wait for the step's time, or for the
  /// controller's answer to the last state) and the command the step will run on. false: the
  /// loop ends now.
  std::function<bool(long pass)> before_step;
  /// What the command in force reports (the monitor's turn, progress).
  std::function<CommandStatus()> status;
  /// Control tick `tick` (0, 1, ...), after the monitor's turn: the command side's turn (lock
  /// step: the planner plans). false: the loop ends now.
  std::function<bool(long tick)> tick;
  /// The tick's log row, after `tick` (its arrays must stay valid until the row is written).
  std::function<LogRow()> row;
  /// One plant step with the command in force, and what follows it (the estimator, the
  /// identifier, states to a planner thread or a transport).
  std::function<void()> step;
};

struct PlantLoopSettings {
  double period_s = 0.01;  ///< control period, 1 / planner.rate_hz [s]
  /// Plant time the loop runs [s] (infinity: until stopped); the loop ends at the first control
  /// tick at or past it.
  double duration_s = 1.0;
  /// False (the viewer): neither a fall nor the goal ends the loop.
  bool bounded = true;
  bool stop_on_fall = true;  ///< run.stop_on_fall (bounded loops)
  /// True (lock step): a stop request is honoured at control ticks only, so every logged row is
  /// followed by its period and its score; false: before any plant step.
  bool stop_at_ticks = false;
};

/// Runs the loop on `plant` (stepped by parts.step only): before every plant step
/// parts.before_step; at every control tick (each period_s of plant time from the start) the
/// monitor scores the state the last period produced (the run may end: a fall, the goal), then
/// the end of the run, then parts.tick and the log row; then the plant step. A stop request
/// (*stop true) ends it with summary.interrupted set. The summary is the monitor's, not finished.
void RunPlantLoop(const SimulatedPlant& plant, RunMonitor& monitor,
                  const PlantLoopSettings& settings, const PlantLoopParts& parts, RunLog* log,
                  const ProgressFn& progress, const std::atomic<bool>* stop);

}  // namespace wbmppi
