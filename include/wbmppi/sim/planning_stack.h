#pragma once
/// @file
/// The planner side of a closed loop: planner model, task and MPPI planner, built from a RunConfig.

#include <memory>

#include "wbmppi/config/run_config.h"
#include "wbmppi/planner/mppi_planner.h"
#include "wbmppi/sim/mujoco_model.h"
#include "wbmppi/sim/mujoco_plant.h"
#include "wbmppi/task/walk_task.h"

namespace wbmppi {

struct PlanningStack {
  ModelPtr model;  ///< planner model: scene applied, solver overrides applied
  std::unique_ptr<WalkTask> task;
  std::unique_ptr<MppiPlanner> planner;  ///< plan reset to the plant's initial controls
};

/// Loads the planner model, checks it against the plant's, builds task and planner. Throws
/// ConfigError.
PlanningStack BuildPlanningStack(const RunConfig& config, const MujocoPlant& plant);

/// The planner side alone, for a controller whose plant is elsewhere: call
/// planner->ResetPlan(measured joint angles, time) at the first state. Throws ConfigError.
PlanningStack BuildPlanningStack(const RunConfig& config);

}  // namespace wbmppi
