#include "wbmppi/sim/planning_stack.h"

#include "wbmppi/sim/scene.h"

namespace wbmppi {

PlanningStack BuildPlanningStack(const RunConfig& config) {
  PlanningStack s;
  s.model = LoadScene(config.model.planner, "planner", config.scene);
  ApplySolver(s.model.get(), config.model.planner_solver);
  s.task = std::make_unique<WalkTask>(s.model.get(), config.task, config.planner.horizon);
  s.planner = std::make_unique<MppiPlanner>(s.model.get(), config.planner, *s.task);
  return s;
}

PlanningStack BuildPlanningStack(const RunConfig& config, const MujocoPlant& plant) {
  PlanningStack s = BuildPlanningStack(config);
  CheckCompatible(s.model.get(), plant.model());
  s.planner->ResetPlan(plant.data()->ctrl, plant.time());
  return s;
}

}  // namespace wbmppi
