#pragma once
/// @file
/// What the planner needs from a task: a reference for the horizon and a stage cost.

#include <mujoco/mujoco.h>

namespace wbmppi {

/// A task scores rollouts. The planner calls BeginIteration() once per planning iteration on the
/// planning thread, then StageCost() concurrently from its workers. Neither may allocate, lock or
/// do I/O. Everything else (goal phases, success checks) belongs to the task's owner, not to the
/// planner.
class Task {
 public:
  virtual ~Task() = default;

  /// Prepares the references for the rollouts of one iteration.
  /// @param model the planner's model. @param start the start state, after mj_forward.
  /// @param t0 start time [s] of the horizon; step k of a rollout ends at t0 + k * dt.
  /// @param horizon number of steps T; never more than the horizon the task was set up with.
  virtual void BeginIteration(const mjModel* model, const mjData* start, double t0, int horizon,
                              double dt) = 0;

  /// Cost of the state `data` reached at the end of rollout step `step` (1..T) with `data->ctrl`
  /// applied. Must be thread-safe (const, reading only what BeginIteration prepared).
  virtual double StageCost(const mjModel* model, const mjData* data, int step) const = 0;

  /// True if the task has reference controls (ReferenceControl) for a planner that plans offsets
  /// from them (planner.feedforward). Constant over the task's life.
  virtual bool has_reference_controls() const { return false; }

  /// The reference controls (nu values, the model's control units) for time t0 + step * dt of the
  /// last BeginIteration, step 0..horizon. Called on the planning thread after BeginIteration
  /// only, when has_reference_controls(). Allocation-free.
  virtual void ReferenceControl(int step, double* u) const { (void)step, (void)u; }
};

}  // namespace wbmppi
