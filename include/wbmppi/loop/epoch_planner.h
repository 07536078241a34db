#pragma once
/// @file
/// One planner iteration on an epoch-stamped state, written once for the planner thread and the
/// lock-step controller: what an epoch means, the plan's restart and the delay compensation.

#include <memory>

#include "wbmppi/loop/control_step.h"
#include "wbmppi/loop/state_predictor.h"
#include "wbmppi/planner/compensation_config.h"
#include "wbmppi/planner/planner.h"
#include "wbmppi/task/task_program.h"

namespace wbmppi {

/// Plans on StateSamples as every loop with a safety layer hands them over: a state of epoch 0
/// (not running) is not planned on; the first state of a new epoch restarts the plan from its
/// q_init (nu joint targets; empty: the plan is kept) at its time; then one PlanStepAhead, from
/// the state predicted ahead when the compensation is on. Planner and task program belong to
/// the caller and are used on the caller's thread only. Allocation-free per iteration.
class EpochPlanner {
 public:
  EpochPlanner(Planner& planner, TaskProgram& task) : planner_(&planner), task_(task) {}

  /// planner.compensation (when enabled): plan from the state predicted ahead over the given
  /// latency and actuation delay (plus a measured latency, see Plan). `model` is the planner
  /// model (copied), `dt` the planner's step [s].
  void set_compensation(const CompensationConfig& c, const mjModel* model, double dt);
  const CompensationConfig& compensation() const { return compensation_; }
  /// Replaces the planner (a rebuilt planner with another horizon, between iterations).
  void set_planner(Planner& planner) { planner_ = &planner; }
  Planner& planner() { return *planner_; }

  /// The epoch of the last state planned on (0: none yet).
  long epoch() const { return epoch_; }

  /// One iteration from `x` into `out` (its plan, epoch, state_time and planning_ms: the wall
  /// time of the restart, the prediction and the iteration [ms]). `measured_latency_s`, when
  /// positive and compensation.measure_latency, is added to the latency predicted over. Returns
  /// false, and changes nothing, for a state of epoch 0.
  bool Plan(const StateSample& x, double measured_latency_s, PlanSample* out);

  /// The latency the last iteration predicted over [s] (0 without compensation).
  double ahead_s() const { return ahead_s_; }

 private:
  Planner* planner_;
  TaskProgram& task_;
  CompensationConfig compensation_;
  std::unique_ptr<StatePredictor> predictor_;
  long epoch_ = 0;
  double ahead_s_ = 0;
};

}  // namespace wbmppi
