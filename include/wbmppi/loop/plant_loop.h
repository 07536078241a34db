#pragma once
/// @file
/// The loop core: every closed loop's schedule, written once. Each front end composes it from its
/// parts and the state it runs on. On a simulated plant (ClosedLoop: its own planner, inline or on
/// a PlannerThread; SimRobotNode: a controller over a transport) a pass is one plant step; on a
/// robot reached through a transport (ControllerNode) the state is the controller's estimate and a
/// pass is one new estimate, the robot stepping on its own. The core owns the schedule
/// of control ticks, the monitor's turn (fall, goal), progress, the end of the run, the stop
/// request and the log's rows.

#include <array>
#include <atomic>
#include <functional>

#include "wbmppi/eval/run_log.h"
#include "wbmppi/eval/run_monitor.h"
#include "wbmppi/robot/robot_state_view.h"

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
  /// identifier, states to a planner thread or a transport); nothing where the robot is remote.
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

/// The loop on `state` (a plant's, stepped by parts.step only; or an estimate the parts
/// update), one pass at a time: before every pass parts.before_step; at every control tick (each
/// period_s of the state's time from its time at the start) the monitor scores the state the last
/// period produced (the run may end: a fall, the goal), then the end of the run, then parts.tick
/// and the log row; then parts.step. Ticks that a state's time jumped over in one pass (a remote
/// robot's dropped states) are skipped: one tick, one row for the newest state. A stop request
/// (*stop true) ends it with summary.interrupted set. The summary is the monitor's, not finished.
/// Everything given must outlive the loop.
class PlantLoop {
 public:
  PlantLoop(const RobotStateView& state, RunMonitor& monitor, const PlantLoopSettings& settings,
            PlantLoopParts parts, RunLog* log, ProgressFn progress, const std::atomic<bool>* stop);

  /// One pass; false once the loop has ended (it stays ended).
  bool Pass();

 private:
  bool Stopped();
  RobotStateView state_;
  RunMonitor& monitor_;
  PlantLoopSettings settings_;
  PlantLoopParts parts_;
  RunLog* log_;
  ProgressFn progress_;
  const std::atomic<bool>* stop_;
  double t_start_, t_end_;
  long pass_ = 0, tick_ = 0;
  bool ended_ = false;
};

/// Runs a PlantLoop's passes until it ends (a front end whose passes are plant steps).
void RunPlantLoop(const RobotStateView& state, RunMonitor& monitor,
                  const PlantLoopSettings& settings, const PlantLoopParts& parts, RunLog* log,
                  const ProgressFn& progress, const std::atomic<bool>* stop);

}  // namespace wbmppi
