#pragma once
/// @file
/// What every planner offers the loop: plan from a state at a time, publish a time-indexed Plan.

#include <mujoco/mujoco.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include "wbmppi/planner/mppi_config.h"
#include "wbmppi/planner/plan.h"
#include "wbmppi/planner/root_paths.h"
#include "wbmppi/task/task.h"

namespace wbmppi {

/// A receding-horizon planner over spline knots of the actuators' controls. The closed loop (a
/// planner thread or the synchronous runner) calls Iterate() once per control step from the newest
/// state and applies plan() at the plant's time until the next one. Iterate() is not reentrant; a
/// planner is owned by one thread. After construction Iterate() does not touch the heap, take
/// locks other than its rollout pool's, throw or do I/O.
class Planner {
 public:
  virtual ~Planner() = default;

  /// Sets every knot of the plan to u (nu values, clamped to the control ranges) and anchors it at
  /// time t [s].
  virtual void ResetPlan(const double* u, double t) = 0;

  /// Runs one iteration from the state (qpos: nq, qvel: nv of the planner model) at time t [s];
  /// returns the new plan (valid until the next call).
  virtual const Plan& Iterate(const double* qpos, const double* qvel, double time) = 0;

  /// Takes over another plan (any knot layout), re-sampled at this planner's knot times from the
  /// other plan's start time: no jump in the commanded controls.
  virtual void AdoptPlan(const Plan& other) = 0;

  /// The newest plan.
  virtual const Plan& plan() const = 0;

  /// Diagnostics of the last iteration: cost of the nominal (sample 0, the plan before the
  /// update) and of the best sample.
  virtual double nominal_cost() const = 0;
  virtual double best_cost() const = 0;

  /// Live tuning between iterations (the planning thread): the temperature (planners without one
  /// return false) and a factor on every actuator's noise scale. Both return false and change
  /// nothing for a value that is not positive and finite. Allocation-free.
  virtual bool SetTemperature(double lambda) = 0;
  virtual bool ScaleNoise(double factor) = 0;
  /// The current temperature (0 for planners without one) and noise std per actuator.
  virtual double temperature() const = 0;
  virtual const std::vector<double>& noise_scale() const = 0;

  /// The planner's own copy of its model, for changes of its parameters between iterations
  /// (masses, gains, friction: an identified model), never of its structure; nullptr in robust
  /// mode (its rollouts run in other models).
  virtual mjModel* mutable_model() = 0;
  /// Rollouts simulated per Iterate() call (for comparisons at an equal compute budget).
  virtual int rollouts_per_iteration() const = 0;
  /// Rollout threads, the caller included.
  virtual int threads() const = 0;
  /// Iterations run so far.
  virtual std::uint64_t iteration() const = 0;
  /// Records the root's path in every sample from the next iteration on, a point every `stride`
  /// rollout steps (for visualisation; no result changes). Setup only. Throws ConfigError for a
  /// model without a free joint.
  virtual void RecordRootPaths(int stride) = 0;
  /// The last iteration's root paths (samples 0 unless recorded), `best` its best sample.
  virtual RootPaths root_paths() const = 0;

  /// Real time (planner.time_budget): the fraction of a control period an iteration's rollouts
  /// may take on the wall clock; 0: no limit.
  virtual double time_budget() const = 0;
  /// A wall-clock deadline for the rollouts of the next iterations: a rollout that would end
  /// after it is not started and the iteration plans on those that ran (the nominal always runs).
  /// steady_clock::time_point::max() (the default): none. Lock step never sets one, so its
  /// results do not depend on the machine's speed.
  virtual void set_deadline(std::chrono::steady_clock::time_point deadline) = 0;
  /// Samples (rollouts, in robust mode each) the last Iterate() did not run for its deadline, and
  /// all it had.
  virtual int samples_not_run() const = 0;
  virtual int samples_planned() const = 0;
};

/// The planner a sampling config selects, over `model` (copied) scoring with `task` (must outlive
/// it). `rollout_models` (same structure as `model`): domain-randomised rollouts in them, as
/// config.robust says (RolloutEngine::SetRolloutModels); empty: in `model` alone. Throws
/// ConfigError.
std::unique_ptr<Planner> MakePlanner(const mjModel* model, const MppiConfig& config, Task& task,
                                     const std::vector<const mjModel*>& rollout_models = {});

}  // namespace wbmppi
