#pragma once
/// @file
/// The planner side of one control step, and what crosses between the planner and the plant: the
/// one place where Observe -> Iterate -> publish and a log row are written.

#include <array>
#include <vector>

#include "wbmppi/eval/run_log.h"
#include "wbmppi/loop/state_predictor.h"
#include "wbmppi/planner/plan.h"
#include "wbmppi/planner/planner.h"
#include "wbmppi/task/task_program.h"

namespace wbmppi {

/// A state handed to the planner (planner-model layout). `epoch` 0 means "not running": a planner
/// thread idles; a new epoch restarts the plan from `q_init` (nu joint targets; empty: keep the
/// plan) at `time`.
struct StateSample {
  double time = 0;  ///< [s]
  std::vector<double> qpos, qvel;
  long epoch = 1;
  std::vector<double> q_init;
};

/// A plan handed to the plant, with what the plant side logs and scores.
struct PlanSample {
  /// @param path_values root path values to hold (RootPaths samples x points x 3), so that
  /// copying paths in (and copying the sample) is allocation-free.
  explicit PlanSample(const Plan& p, std::size_t path_values = 0)
      : plan(p), root_xyz(path_values, 0.0) {}
  Plan plan;
  long epoch = 0;       ///< the epoch of the state it was planned from
  long iteration = -1;  ///< planner iteration index (-1: the initial plan)
  /// Time [s] of the state it was planned from (before any prediction ahead; the initial plan:
  /// the run's start).
  double state_time = 0;
  int phase = 0;                       ///< active goal phase
  int completed = 0;                   ///< goal phases completed
  std::array<double, 3> goal{};        ///< the active phase's goal [m] (task.Goal)
  std::array<double, 2> final_goal{};  ///< the last phase's goal, horizontal [m] (task.scoring())
  double cost_nominal = 0, cost_best = 0;
  double planning_ms = 0;  ///< duration of Iterate() [ms] (wall clock)
  /// The iteration's root paths when the planner records them (Planner::RecordRootPaths);
  /// paths() views them (samples 0 before the first such iteration).
  std::vector<double> root_xyz;
  RootPaths path_shape;  ///< its xyz unused: paths() points it into root_xyz
  RootPaths paths() const {
    RootPaths r = path_shape;
    r.xyz = root_xyz.data();
    if (root_xyz.size() < static_cast<std::size_t>(r.samples) * r.points * 3) r.samples = 0;
    return r;
  }
};

/// Root path values (samples x points x 3) of what `planner` records (0: nothing).
inline std::size_t PathValues(const Planner& planner) {
  const RootPaths r = planner.root_paths();
  return static_cast<std::size_t>(r.samples) * r.points * 3;
}

/// Observes the state, runs one planner iteration from it and writes the plan and its data to
/// `out` (planning_ms left to the caller). Allocation-free (the plan's shape never changes).
void PlanStep(TaskProgram& task, Planner& planner, const double* qpos, const double* qvel,
              double time, PlanSample* out);

/// PlanStep from the state predicted `ahead` seconds past `time` under the planner's current plan
/// (delay compensation) when `predictor` is given, else PlanStep from the state itself. The one
/// place the prediction is applied, for the inline planner, the planner thread and the lock-step
/// controller.
void PlanStepAhead(StatePredictor* predictor, double ahead, TaskProgram& task, Planner& planner,
                   const double* qpos, const double* qvel, double time, PlanSample* out);

/// A log row of the plant state `d` at its time under plan sample `p`; `u` (nu) receives the plan
/// evaluated at that time, `estimate` (10 values or nullptr) the estimator's root state.
LogRow MakeLogRow(const mjData* d, const PlanSample& p, double* u, const double* estimate);

}  // namespace wbmppi
