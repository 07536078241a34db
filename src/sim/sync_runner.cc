#include "wbmppi/sim/sync_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "wbmppi/sim/run_monitor.h"

namespace wbmppi {

SyncRunner::SyncRunner(const RunConfig& config)
    : config_(config),
      plant_(config),
      stack_(BuildPlanningStack(config, plant_)),
      cost_data_(mj_makeData(stack_.model.get())) {
  if (config.estimator.enabled) {
    sensors_ = std::make_unique<SimulatedSensors>(plant_.model(), config.estimator.sensors);
    estimator_ = std::make_unique<StateEstimator>(stack_.model.get(), config.estimator);
    estimator_->Reset(plant_.data()->qpos);
  }
}

namespace {

// Accumulates squared estimation errors against the plant's truth.
class EstimationErrors {
 public:
  void Add(const mjModel* m, const double* est_qpos, const double* est_qvel, const mjData* truth) {
    double dp = 0, dv = 0, dw = 0, dq = 0;
    for (int i = 0; i < 3; ++i) {
      dp += std::pow(est_qpos[i] - truth->qpos[i], 2);
      dv += std::pow(est_qvel[i] - truth->qvel[i], 2);
      dw += std::pow(est_qvel[3 + i] - truth->qvel[3 + i], 2);
    }
    double qe[4], qt[4] = {truth->qpos[3], -truth->qpos[4], -truth->qpos[5], -truth->qpos[6]};
    mju_mulQuat(qe, qt, est_qpos + 3);
    const double angle =
        2 * std::atan2(std::sqrt(qe[1] * qe[1] + qe[2] * qe[2] + qe[3] * qe[3]), std::abs(qe[0]));
    for (int i = 6; i < m->nv && i < 18; ++i) dq += std::pow(est_qvel[i] - truth->qvel[i], 2) / 12;
    sum_p_ += dp;
    sum_v_ += dv;
    sum_w_ += dw;
    sum_a_ += angle * angle;
    sum_q_ += dq;
    max_p_ = std::max(max_p_, std::sqrt(dp));
    ++n_;
  }
  EstimationStats Stats(long rejected) const {
    EstimationStats s;
    const double n = std::max(1L, n_);
    s.position_rms_m = std::sqrt(sum_p_ / n);
    s.attitude_rms_deg = std::sqrt(sum_a_ / n) * 180 / M_PI;
    s.linear_velocity_rms_mps = std::sqrt(sum_v_ / n);
    s.angular_velocity_rms_radps = std::sqrt(sum_w_ / n);
    s.joint_velocity_rms_radps = std::sqrt(sum_q_ / n);
    s.position_max_m = max_p_;
    s.rejected_measurements = rejected;
    return s;
  }

 private:
  double sum_p_ = 0, sum_v_ = 0, sum_w_ = 0, sum_a_ = 0, sum_q_ = 0, max_p_ = 0;
  long n_ = 0;
};

}  // namespace

RunSummary SyncRunner::Run(RunLog* log, const ProgressFn& progress, const std::atomic<bool>* stop) {
  const RunSettings& rs = config_.run;
  const double period = 1.0 / config_.planner.rate_hz;
  RunMonitor monitor(config_, plant_);
  monitor.summary().threads = stack_.planner->threads();
  const mjData* d = plant_.data();
  const double t_start = d->time;
  std::vector<double> u(plant_.model()->nu);
  const mjModel* pm = plant_.model();
  std::vector<double> est_qpos(d->qpos, d->qpos + pm->nq), est_qvel(d->qvel, d->qvel + pm->nv);
  SensorSample sample;
  EstimationErrors errors;
  // Closed-loop cost: the task's stage cost of the true state every planner dt, with the step
  // index into the current iteration's references (clamped to the horizon).
  const mjModel* cm = stack_.model.get();
  mjData* cd = cost_data_.get();
  const double cost_dt = config_.planner.dt;
  double next_cost = t_start, closed_loop_cost = 0, iteration_start = t_start;
  auto add_cost = [&] {
    mju_copy(cd->qpos, d->qpos, cm->nq);
    mju_copy(cd->qvel, d->qvel, cm->nv);
    mju_copy(cd->ctrl, d->ctrl, cm->nu);
    cd->time = d->time;
    mj_forward(cm, cd);
    const int k = std::clamp(static_cast<int>(std::lround((d->time - iteration_start) / cost_dt)),
                             0, config_.planner.horizon);
    closed_loop_cost += stack_.task->StageCost(cm, cd, k);
    next_cost += cost_dt;
  };

  for (long it = 0;; ++it) {
    if (t_start + it * period >= t_start + rs.duration_s - 1e-9) break;
    if (stop && stop->load()) {
      monitor.summary().interrupted = true;
      break;
    }
    const double* qpos = d->qpos;
    const double* qvel = d->qvel;
    if (estimator_) {
      estimator_->State(est_qpos.data(), est_qvel.data());
      qpos = est_qpos.data();
      qvel = est_qvel.data();
    }
    stack_.task->Observe(qpos, d->time);
    const auto t0 = std::chrono::steady_clock::now();
    const Plan& plan = stack_.planner->Iterate(qpos, qvel, d->time);
    iteration_start = d->time;
    if (d->time >= next_cost - 1e-9) add_cost();
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    monitor.AddPlanningTime(ms);
    if (log) {
      plan.Evaluate(d->time, u.data());
      LogRow row;
      row.time = d->time;
      row.phase = stack_.task->goals().index();
      const auto goal = stack_.task->Goal(d->qpos);
      row.goal = goal.data();
      row.qpos = d->qpos;
      row.qvel = d->qvel;
      row.ctrl = u.data();
      row.cost_nominal = stack_.planner->nominal_cost();
      row.cost_best = stack_.planner->best_cost();
      row.planning_ms = ms;
      double est[10];
      if (estimator_) {
        for (int i = 0; i < 7; ++i) est[i] = est_qpos[i];
        for (int i = 0; i < 3; ++i) est[7 + i] = est_qvel[i];
        row.estimate = est;
      }
      log->Write(row);
    }
    const double t_next = t_start + (it + 1) * period;
    while (d->time < t_next - 1e-9) {
      plant_.Step(plan);
      if (d->time >= next_cost - 1e-9 && d->time < t_start + rs.duration_s - 1e-9) add_cost();
      if (!estimator_) continue;
      sensors_->Sample(pm, d, &sample);
      estimator_->Update(sample, pm->opt.timestep);
      estimator_->State(est_qpos.data(), est_qvel.data());
      errors.Add(pm, est_qpos.data(), est_qvel.data(), d);
    }
    const bool fell =
        monitor.Update(plant_, stack_.task->goals().index(), stack_.task->goals().completed());
    if ((fell && rs.stop_on_fall) || monitor.Done()) break;
    if (progress)
      progress(Progress{d->time, stack_.task->goals().index(), stack_.task->goals().size(),
                        monitor.summary().final_position_error_m, ms});
  }
  RunSummary summary = monitor.Finish();
  summary.closed_loop_cost = closed_loop_cost;
  if (estimator_) summary.estimation = errors.Stats(estimator_->rejected());
  return summary;
}

}  // namespace wbmppi
