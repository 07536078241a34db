#pragma once
/// @file
/// The closed loop with the planner in this process (`wbmppi run`, `run --realtime`, `view`): the
/// loop core (plant_loop.h) composed with a clock (lock step or the wall clock) and where the
/// planner runs (inline, or on its own PlannerThread). Observation
/// delay, delay compensation, the estimator, the closed-loop cost, pushes (in the plant), logging,
/// monitoring and fall checks live here, so every front end has all of them.

#include <array>
#include <atomic>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "wbmppi/config/run_config.h"
#include "wbmppi/eval/run_log.h"
#include "wbmppi/eval/run_summary.h"
#include "wbmppi/identify/model_identifier.h"
#include "wbmppi/loop/control_step.h"
#include "wbmppi/loop/estimation_loop.h"
#include "wbmppi/loop/identified_planner_model.h"
#include "wbmppi/loop/planner_thread.h"
#include "wbmppi/loop/planning_stack.h"
#include "wbmppi/loop/plant_loop.h"
#include "wbmppi/loop/triple_buffer.h"
#include "wbmppi/loop/wall_clock.h"
#include "wbmppi/plant/simulated_plant.h"

namespace wbmppi {

/// How the plant's time relates to the planner's.
enum class LoopClock {
  /// The planner runs inline at every control tick and the plant waits for it: exactly 1/rate_hz
  /// of plant time per iteration, results independent of the machine's speed and thread count.
  kLockStep,
  /// Plant step k is due k dt of wall time after the start; the planner runs on its own thread,
  /// the plant steps with the newest plan it published (as on hardware).
  kWallClock,
};

struct LoopSettings {
  LoopClock clock = LoopClock::kLockStep;
  /// Wall clock: a step found due more than this long ago restarts the schedule [s], so a loop
  /// that stalled (a paused viewer, a slow frame) does not race to catch up; infinite: never.
  double max_lag_s = std::numeric_limits<double>::infinity();
  /// False (the viewer): run until stopped, whatever run.duration_s, a fall or the goal say.
  bool bounded = true;
  /// The longest horizon the planner will use (live changes included) [steps]; 0: the config's.
  int max_horizon = 0;
};

/// Optional calls into a front end, all on the plant's thread.
struct LoopHooks {
  /// Before each plant step: false skips the step (a paused viewer); the clock goes on.
  std::function<bool()> run_step;
  /// After each plant step, with the plant's data and the plan sample it stepped with.
  std::function<void(const mjData*, const PlanSample&)> after_step;
};

/// The log's columns after the fixed ones for this config: with identify.enabled, id_<parameter>
/// and id_<parameter>_std for each estimated parameter (RunLog's extra columns).
std::vector<std::string> LogExtraColumns(const RunConfig& config);

/// One control tick every 1/rate_hz of plant time: the monitor scores the state the last period
/// produced (fall, goal: the run may end), the planner side takes its turn (lock step: observe and
/// iterate from the state the planner sees; wall clock: the newest published plan is already in
/// force), and a log row is written. Between ticks the plant steps with the plan in force, the
/// estimator (estimator.enabled) reads its sensors after every step and the planner's state
/// (truth or estimate, plant.perturb.state_delay_s late, in the planner model's layout) is
/// refreshed. Throws ConfigError from the constructor; Run() rethrows an error raised on the
/// planner thread.
class ClosedLoop {
 public:
  explicit ClosedLoop(const RunConfig& config, const LoopSettings& settings = {});
  ~ClosedLoop();
  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;

  /// Runs once: to run.duration_s of plant time (or a fall with run.stop_on_fall, the goal with
  /// run.stop_on_success, or *stop becoming true). Logs every control tick to `log` if given.
  RunSummary Run(RunLog* log = nullptr, const ProgressFn& progress = nullptr,
                 const std::atomic<bool>* stop = nullptr, const LoopHooks& hooks = {});

  const RunConfig& config() const { return config_; }
  const SimulatedPlant& plant() const { return plant_; }
  PlanningStack& stack() { return stack_; }
  const PlanningStack& stack() const { return stack_; }
  /// The planner's thread (wall clock; nullptr in lock step). Set its hook before Run().
  PlannerThread* planner_thread() { return planner_thread_.get(); }
  /// Wall clock: control steps so far (after the first), and those that ran on a stale plan: no
  /// new plan had arrived since the step before (the iteration due to replace it had not
  /// finished), so the step ran on a plan more than one period old. Read on the loop's thread
  /// (in its hooks). Lock step plans every step: 0.
  long control_steps() const { return control_steps_; }
  long stale_steps() const { return stale_steps_; }
  /// The online identifier (identify.enabled; else nullptr). Read on the loop's thread.
  const ModelIdentifier* identifier() const { return identifier_.get(); }

 private:
  StateView Source();  // the estimate, or the plant's truth in the planner's layout
  IdentificationStats IdentificationSummary(double step_ms_total) const;

  RunConfig config_;
  LoopSettings settings_;
  SimulatedPlant plant_;
  PlanningStack stack_;
  std::unique_ptr<EstimationLoop> estimation_;  // estimator.enabled
  std::unique_ptr<MappedState> seen_;           // the truth in the planner's layout
  WallClock clock_;
  std::unique_ptr<PlannerThread> planner_thread_;  // wall clock
  long control_steps_ = 0, stale_steps_ = 0;
  std::unique_ptr<ModelIdentifier> identifier_;            // identify.enabled
  std::unique_ptr<IdentifiedPlannerModel> planner_model_;  // identify.plan_on_estimate
  // Wall clock: the planned values for the planner thread.
  TripleBuffer<PlannedParameters> planned_{{}};
};

}  // namespace wbmppi
