#pragma once
/// @file
/// The closed-loop cost of a run: the task's stage cost of the true state, summed every planner
/// step (the measure the planner comparisons and ablations rank by).

#include <mujoco/mujoco.h>

#include "wbmppi/plant/mujoco_model.h"
#include "wbmppi/plant/state_map.h"
#include "wbmppi/task/task.h"

namespace wbmppi {

/// Evaluates `cost` on the plant's state mapped into the planner model's layout, with the step
/// index into the current iteration's references (clamped to the horizon). The task's references
/// are the planner's: use it only where the planner does not run at the same time (lock step).
/// Allocation-free after construction.
class ClosedLoopCost {
 public:
  /// @param model the planner model. @param from_plant the plant's layout to the planner's.
  /// @param dt the planner's step [s], also the cost's period. @param horizon the planner's steps.
  /// @param t_start the run's start time [s] (the first stage is due then).
  ClosedLoopCost(const mjModel* model, const Task& cost, const StateMap& from_plant, double dt,
                 int horizon, double t_start);

  /// If a stage is due at the plant's time: the stage cost of the plant state `d` (its ctrl
  /// included), `iteration_start` [s] the time of the state the plan in force was planned from.
  void AddIfDue(const mjData* d, double iteration_start);
  /// A run that stopped early (a fall) is charged its last stage cost for every stage it did not
  /// run up to `t_end` [s], so a fall never scores below a run that stayed up for the whole run.
  void ChargeRemaining(double t_end);
  /// Whether a stage is due at time `t` [s].
  bool Due(double t) const { return t >= next_ - 1e-9; }
  double total() const { return total_; }

 private:
  const mjModel* model_;
  const Task& cost_;
  MappedState truth_;
  DataPtr data_;
  double dt_;
  int horizon_;
  double next_;
  double total_ = 0, last_ = 0;
};

}  // namespace wbmppi
