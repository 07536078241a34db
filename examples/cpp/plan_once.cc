// One planning iteration from the config's start state: prints the planner, its rollouts, the
// nominal and best costs and the first knot of the new plan.
#include <mujoco/mujoco.h>

#include <cstdio>
#include <exception>

#include "wbmppi/config/run_config.h"
#include "wbmppi/loop/planning_stack.h"
#include "wbmppi/plant/mujoco_model.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: plan_once CONFIG.yaml [key.path=value ...]\n");
    return 2;
  }
  try {
    const wbmppi::RunConfig config = wbmppi::LoadRunConfig(argv[1], {argv + 2, argv + argc});
    wbmppi::PlanningStack stack = wbmppi::BuildPlanningStack(config);
    const mjModel* m = stack.model.get();
    wbmppi::DataPtr d(mj_makeData(m));
    mj_resetDataKeyframe(m, d.get(), wbmppi::KeyframeId(m, config.model.keyframe, "planner"));
    mj_forward(m, d.get());
    stack.planner->ResetPlan(d->ctrl, d->time);  // hold the keyframe's controls
    stack.task->Observe(d->qpos, d->time);
    const wbmppi::Plan& plan = stack.planner->Iterate(d->qpos, d->qvel, d->time);
    std::printf("rollouts %d  nominal cost %.6g  best cost %.6g\nfirst knot:",
                stack.planner->rollouts_per_iteration(), stack.planner->nominal_cost(),
                stack.planner->best_cost());
    for (int i = 0; i < plan.nu(); ++i) std::printf(" %.4f", plan.knot_values()[i]);
    std::printf("\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
