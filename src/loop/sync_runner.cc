#include "wbmppi/loop/sync_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "wbmppi/eval/run_monitor.h"
#include "wbmppi/loop/control_step.h"
#include "wbmppi/loop/observation_delay.h"
#include "wbmppi/loop/state_predictor.h"

namespace wbmppi {

SyncRunner::SyncRunner(const RunConfig& config)
    : config_(config),
      plant_(config),
      stack_(BuildPlanningStack(config, plant_)),
      cost_data_(mj_makeData(stack_.model.get())) {
  if (config.estimator.enabled)
    estimation_ = std::make_unique<EstimationLoop>(
        plant_.model(), plant_.robot(), stack_.model.get(),
        RobotDescription::FromModel(stack_.model.get(), config.robot, "planner"),
        *stack_.from_plant, config.estimator, plant_.data());
}

RunSummary SyncRunner::Run(RunLog* log, const ProgressFn& progress, const std::atomic<bool>* stop) {
  const RunSettings& rs = config_.run;
  const double period = 1.0 / config_.planner.rate_hz;
  RunMonitor monitor(config_.run, stack_.task->scoring(), config_.planner.seed, plant_);
  monitor.summary().threads = stack_.planner->threads();
  monitor.summary().rollouts_per_step = stack_.planner->rollouts_per_iteration();
  const mjData* d = plant_.data();
  const double t_start = d->time;
  std::vector<double> u(plant_.model()->nu);
  PlanSample step(stack_.planner->plan());
  // Closed-loop cost: the task's stage cost of the true state every planner dt, with the step
  // index into the current iteration's references (clamped to the horizon).
  const mjModel* cm = stack_.model.get();
  mjData* cd = cost_data_.get();
  const Task& cost = stack_.task->cost();
  const double cost_dt = config_.planner.dt;
  double next_cost = t_start, closed_loop_cost = 0, iteration_start = t_start, last_stage = 0;
  // The plant's states in the planner model's layout (the same pointers when the layouts agree).
  const StateMap& map = *stack_.from_plant;
  MappedState truth(map), seen(map);
  auto add_cost = [&] {
    truth.Set(d->qpos, d->qvel);
    mju_copy(cd->qpos, truth.qpos(), cm->nq);
    mju_copy(cd->qvel, truth.qvel(), cm->nv);
    mju_copy(cd->ctrl, d->ctrl, cm->nu);
    cd->time = d->time;
    mj_forward(cm, cd);
    const int k = std::clamp(static_cast<int>(std::lround((d->time - iteration_start) / cost_dt)),
                             0, config_.planner.horizon);
    last_stage = cost.StageCost(cm, cd, k);
    closed_loop_cost += last_stage;
    next_cost += cost_dt;
  };

  // The planner sees the estimate or the truth (both in its model's layout),
  // plant.perturb.state_delay_s late.
  const int delay = plant_.state_delay_steps();
  auto source = [&] {
    if (estimation_) return StateView{estimation_->qpos(), estimation_->qvel()};
    seen.Set(d->qpos, d->qvel);
    return StateView{seen.qpos(), seen.qvel()};
  };
  const StateView first = source();
  ObservationDelay observed(delay, cm->nq, cm->nv, first.qpos, first.qvel);
  // Delay compensation: in lock step the planning latency is zero, so only the given latency and
  // actuation delay are predicted over.
  const CompensationConfig& comp = config_.planner.compensation;
  std::unique_ptr<StatePredictor> predictor;
  if (comp.enabled)
    predictor = std::make_unique<StatePredictor>(cm, comp.step_s(config_.planner.dt));
  const double ahead = comp.given_ahead_s();
  const double lead = comp.command_lead_s();
  for (long it = 0;; ++it) {
    if (t_start + it * period >= t_start + rs.duration_s - 1e-9) break;
    if (stop && stop->load()) {
      monitor.summary().interrupted = true;
      break;
    }
    const StateView now = delay ? StateView{observed.qpos(), observed.qvel()} : source();
    const double* qpos = now.qpos;
    const double* qvel = now.qvel;
    const auto t0 = std::chrono::steady_clock::now();
    if (predictor) {
      predictor->Predict(qpos, qvel, d->time, stack_.planner->plan(), ahead);
      PlanStep(*stack_.task, *stack_.planner, predictor->qpos(), predictor->qvel(), d->time + ahead,
               &step);
    } else {
      PlanStep(*stack_.task, *stack_.planner, qpos, qvel, d->time, &step);
    }
    iteration_start = d->time;
    if (d->time >= next_cost - 1e-9) add_cost();
    step.planning_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    monitor.AddPlanningTime(step.planning_ms);
    if (log) {
      double est[10];
      if (estimation_) estimation_->TrunkState(est);
      LogRow row = MakeLogRow(d, step, u.data(), estimation_ ? est : nullptr);
      row.applied = plant_.next_applied_ctrl();
      log->Write(row);
    }
    const double t_next = t_start + (it + 1) * period;
    while (d->time < t_next - 1e-9) {
      plant_.Step(step.plan, lead);
      if (d->time >= next_cost - 1e-9 && d->time < t_start + rs.duration_s - 1e-9) add_cost();
      if (estimation_) estimation_->AfterStep(plant_.model(), d);
      if (delay) {
        const StateView s = source();
        observed.Push(s.qpos, s.qvel);
      }
    }
    const bool fell = monitor.Update(plant_, step.phase, step.completed);
    if ((fell && rs.stop_on_fall) || monitor.Done()) break;
    if (progress)
      progress(Progress{d->time, step.phase, stack_.task->goals().size(),
                        monitor.summary().final_position_error_m, step.planning_ms});
  }
  RunSummary summary = monitor.Finish();
  // A run that stopped on a fall is charged its fallen state's stage cost for every stage it did
  // not run, so a fall never scores below a run that stayed up for the whole duration.
  if (summary.fell && rs.stop_on_fall)
    for (double t = next_cost; t < t_start + rs.duration_s - 1e-9; t += cost_dt)
      closed_loop_cost += last_stage;
  summary.closed_loop_cost = closed_loop_cost;
  if (estimation_) summary.estimation = estimation_->Stats();
  return summary;
}

}  // namespace wbmppi
