#include "wbmppi/loop/control_step.h"

namespace wbmppi {

void PlanStep(TaskProgram& task, Planner& planner, const double* qpos, const double* qvel,
              double time, PlanSample* out) {
  task.Observe(qpos, time);
  const Plan& plan = planner.Iterate(qpos, qvel, time);
  out->plan.CopyFrom(plan);
  out->iteration = static_cast<long>(planner.iteration()) - 1;
  out->phase = task.goals().index();
  out->completed = task.goals().completed();
  out->goal = task.Goal(qpos);
  out->final_goal = task.scoring().final_goal;
  out->cost_nominal = planner.nominal_cost();
  out->cost_best = planner.best_cost();
  const RootPaths paths = planner.root_paths();
  if (paths.samples > 0) {
    out->root_xyz.assign(paths.xyz,
                         paths.xyz + static_cast<std::size_t>(paths.samples) * paths.points * 3);
    out->path_shape = paths;
  }
}

void PlanStepAhead(StatePredictor* predictor, double ahead, TaskProgram& task, Planner& planner,
                   const double* qpos, const double* qvel, double time, PlanSample* out) {
  if (!predictor) return PlanStep(task, planner, qpos, qvel, time, out);
  predictor->Predict(qpos, qvel, time, planner.plan(), ahead);
  PlanStep(task, planner, predictor->qpos(), predictor->qvel(), time + ahead, out);
}

LogRow MakeLogRow(const mjData* d, const PlanSample& p, double* u, const double* estimate) {
  p.plan.Evaluate(d->time, u);
  LogRow row;
  row.time = d->time;
  row.phase = p.phase;
  row.goal = p.goal.data();
  row.qpos = d->qpos;
  row.qvel = d->qvel;
  row.ctrl = u;
  row.cost_nominal = p.cost_nominal;
  row.cost_best = p.cost_best;
  row.planning_ms = p.planning_ms;
  row.estimate = estimate;
  return row;
}

}  // namespace wbmppi
