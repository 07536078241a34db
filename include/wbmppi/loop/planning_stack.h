#pragma once
/// @file
/// The planner side of a closed loop: planner model, task program and planner, built from a
/// RunConfig. The one place that builds them, for every front end.

#include <memory>
#include <optional>
#include <vector>

#include "wbmppi/config/run_config.h"
#include "wbmppi/planner/planner.h"
#include "wbmppi/plant/mujoco_model.h"
#include "wbmppi/plant/simulated_plant.h"
#include "wbmppi/plant/state_map.h"
#include "wbmppi/task/task_program.h"

namespace wbmppi {

/// The planner model: scene applied, planner_contacts made its only contacts (contact_pairs.h),
/// planner_solver applied.
ModelPtr LoadPlannerModel(const RunConfig& config);

/// planner.robust's randomised copies of the planner model (none when planner.robust.models is 1).
std::vector<ModelPtr> MakeRolloutModels(const mjModel* planner_model, const RunConfig& config);

/// Raw pointers to `models`, as MakePlanner takes them.
std::vector<const mjModel*> ModelPointers(const std::vector<ModelPtr>& models);

struct PlanningStack {
  ModelPtr model;  ///< planner model, from LoadPlannerModel
  std::unique_ptr<TaskProgram> task;
  std::unique_ptr<Planner> planner;  ///< plan reset to the plant's initial controls
  /// planner.robust's M randomised planner models (empty when planner.robust.models is 1).
  std::vector<ModelPtr> rollout_models;
  /// The plant's state layout to the planner model's (BuildPlanningStack with a plant; identity
  /// unless the planner model simulates part of the world in fewer coordinates, state_map.h).
  std::optional<StateMap> from_plant;
  /// Pointers to rollout_models, as MakePlanner takes them.
  std::vector<const mjModel*> rollout_model_ptrs() const { return ModelPointers(rollout_models); }
};

/// The task program a config selects, over the planner model. @param max_horizon the longest
/// horizon the planner will use (live changes included). Throws ConfigError.
std::unique_ptr<TaskProgram> MakeTaskProgram(const mjModel* model, const RunConfig& config,
                                             int max_horizon);

/// What a run of this config is scored against, without building the task (for a plant whose
/// planner is elsewhere, e.g. the simulated robot node).
ScoringTargets TaskScoring(const RunConfig& config);

/// Loads the planner model, maps the plant's state layout to it (from_plant), builds task and
/// planner. Throws ConfigError.
PlanningStack BuildPlanningStack(const RunConfig& config, const SimulatedPlant& plant,
                                 int max_horizon = 0);

/// The planner side alone, for a controller whose plant is elsewhere: call
/// planner->ResetPlan(measured joint angles, time) at the first state. @param max_horizon 0: the
/// config's horizon. Throws ConfigError.
PlanningStack BuildPlanningStack(const RunConfig& config, int max_horizon = 0);

}  // namespace wbmppi
