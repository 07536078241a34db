#include "wbmppi/sim/sync_runner.h"

#include <chrono>
#include <vector>

#include "wbmppi/sim/run_monitor.h"

namespace wbmppi {

SyncRunner::SyncRunner(const RunConfig& config) : config_(config), plant_(config) {
  planner_model_ = LoadScene(config.model.planner, "planner", config.scene);
  ApplySolver(planner_model_.get(), config.model.planner_solver);
  CheckCompatible(planner_model_.get(), plant_.model());
  task_ = std::make_unique<WalkTask>(planner_model_.get(), config.task, config.planner.horizon);
  planner_ = std::make_unique<MppiPlanner>(planner_model_.get(), config.planner, *task_);
  planner_->ResetPlan(plant_.data()->ctrl, plant_.time());
}

RunSummary SyncRunner::Run(RunLog* log, const ProgressFn& progress, const std::atomic<bool>* stop) {
  const RunSettings& rs = config_.run;
  const double period = 1.0 / config_.planner.rate_hz;
  RunMonitor monitor(config_, plant_);
  monitor.summary().threads = planner_->threads();
  const mjData* d = plant_.data();
  const double t_start = d->time;
  std::vector<double> u(plant_.model()->nu);

  for (long it = 0;; ++it) {
    if (t_start + it * period >= t_start + rs.duration_s - 1e-9) break;
    if (stop && stop->load()) {
      monitor.summary().interrupted = true;
      break;
    }
    task_->Observe(d->qpos, d->time);
    const auto t0 = std::chrono::steady_clock::now();
    const Plan& plan = planner_->Iterate(d->qpos, d->qvel, d->time);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    monitor.AddPlanningTime(ms);
    if (log) {
      plan.Evaluate(d->time, u.data());
      LogRow row;
      row.time = d->time;
      row.phase = task_->goals().index();
      const auto goal = task_->Goal(d->qpos);
      row.goal = goal.data();
      row.qpos = d->qpos;
      row.qvel = d->qvel;
      row.ctrl = u.data();
      row.cost_nominal = planner_->nominal_cost();
      row.cost_best = planner_->best_cost();
      row.planning_ms = ms;
      log->Write(row);
    }
    const double t_next = t_start + (it + 1) * period;
    while (d->time < t_next - 1e-9) plant_.Step(plan);
    const bool fell = monitor.Update(plant_, task_->goals().index(), task_->goals().completed());
    if ((fell && rs.stop_on_fall) || monitor.Done()) break;
    if (progress)
      progress(Progress{d->time, task_->goals().index(), task_->goals().size(),
                        monitor.summary().final_position_error_m, ms});
  }
  return monitor.Finish();
}

}  // namespace wbmppi
