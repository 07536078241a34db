#include "wbmppi/loop/planning_stack.h"

#include <algorithm>

#include "wbmppi/plant/contact_pairs.h"
#include "wbmppi/plant/height_field_contact.h"
#include "wbmppi/plant/perturbation.h"
#include "wbmppi/plant/scene.h"
#include "wbmppi/task/walk_task.h"

namespace wbmppi {

std::unique_ptr<TaskProgram> MakeTaskProgram(const mjModel* model, const RunConfig& config,
                                             int max_horizon) {
  return MakeTask(config.task.kind, TaskSetup{model, &config.task, max_horizon, &config.robot,
                                              config.model.keyframe, &config.task.section});
}

ScoringTargets TaskScoring(const RunConfig& config) {
  ScoringTargets s;
  s.final_goal = {config.task.goals.back().position[0], config.task.goals.back().position[1]};
  s.box_target = {config.task.box_target[0], config.task.box_target[1]};
  s.phases = static_cast<int>(config.task.goals.size());
  return s;
}

ModelPtr LoadPlannerModel(const RunConfig& config) {
  const bool surface = config.model.planner_hfield_contact == HeightFieldContact::kSurface;
  ModelPtr m = LoadSceneWithContacts(
      config.model.planner, "planner", config.scene, config.model.planner_contacts,
      KeyframeXml(config.model.keyframes) + (surface ? SurfaceContactXml() : ""));
  if (surface) MarkSurfaceContact(m.get(), "the planner model '" + config.model.planner + "'");
  ApplySolver(m.get(), config.model.planner_solver);
  ApplyMotorPd(m.get(), config.robot.motor_pd);
  return m;
}

PlanningStack BuildPlanningStack(const RunConfig& config, int max_horizon) {
  PlanningStack s;
  s.model = LoadPlannerModel(config);
  s.task = MakeTaskProgram(s.model.get(), config, std::max(max_horizon, config.planner.horizon));
  s.rollout_models = MakeRolloutModels(s.model.get(), config);
  s.planner = MakePlanner(s.model.get(), config.planner, s.task->cost(), s.rollout_model_ptrs());
  return s;
}

std::vector<ModelPtr> MakeRolloutModels(const mjModel* planner_model, const RunConfig& config) {
  if (config.planner.robust.models <= 1) return {};
  const int root = RobotDescription::FromModel(planner_model, config.robot, "planner").root_body;
  return MakeRobustModels(planner_model, root, config.planner.robust);
}

std::vector<const mjModel*> ModelPointers(const std::vector<ModelPtr>& models) {
  std::vector<const mjModel*> out;
  for (const ModelPtr& m : models) out.push_back(m.get());
  return out;
}

PlanningStack BuildPlanningStack(const RunConfig& config, const SimulatedPlant& plant,
                                 int max_horizon) {
  PlanningStack s = BuildPlanningStack(config, max_horizon);
  s.from_plant.emplace(plant.model(), s.model.get());
  s.planner->ResetPlan(plant.data()->ctrl, plant.time());
  return s;
}

}  // namespace wbmppi
