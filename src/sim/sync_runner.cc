#include "wbmppi/sim/sync_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "wbmppi/config/config_error.h"

namespace wbmppi {

namespace {

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t i = static_cast<std::size_t>(std::ceil(p * v.size())) - 1;
  return v[std::min(i, v.size() - 1)];
}

}  // namespace

SyncRunner::SyncRunner(const RunConfig& config) : config_(config) {
  planner_model_ = LoadModel(config.model.planner, "planner");
  plant_model_ = LoadModel(config.model.plant, "plant");
  CheckCompatible(planner_model_.get(), plant_model_.get());
  const int key = KeyframeId(plant_model_.get(), config.model.keyframe, "plant");
  plant_data_ = DataPtr(mj_makeData(plant_model_.get()));
  mj_resetDataKeyframe(plant_model_.get(), plant_data_.get(), key);
  mj_forward(plant_model_.get(), plant_data_.get());

  trunk_body_ = mj_name2id(plant_model_.get(), mjOBJ_BODY, config.task.trunk_body.c_str());
  if (trunk_body_ < 0)
    throw ConfigError("field 'task.trunk_body': plant model has no body '" +
                      config.task.trunk_body + "'");
  trunk_qpos_ = plant_model_->jnt_qposadr[plant_model_->body_jntadr[trunk_body_]];
  if (config.run.push.enabled) {
    push_body_ = mj_name2id(plant_model_.get(), mjOBJ_BODY, config.run.push.body.c_str());
    if (push_body_ < 0)
      throw ConfigError("field 'run.push.body': plant model has no body '" + config.run.push.body +
                        "'");
  }
  task_ = std::make_unique<WalkTask>(planner_model_.get(), config.task, config.planner.horizon);
  planner_ = std::make_unique<MppiPlanner>(planner_model_.get(), config.planner, *task_);
  planner_->ResetPlan(plant_data_->ctrl, plant_data_->time);
}

bool SyncRunner::Fallen() const {
  const mjData* d = plant_data_.get();
  return d->xpos[3 * trunk_body_ + 2] < config_.run.fall_height ||
         d->xmat[9 * trunk_body_ + 8] < config_.run.min_upright;
}

RunSummary SyncRunner::Run(RunLog* log, const ProgressFn& progress, const std::atomic<bool>* stop) {
  const mjModel* m = plant_model_.get();
  mjData* d = plant_data_.get();
  const RunSettings& rs = config_.run;
  const double period = 1.0 / config_.planner.rate_hz;
  RunSummary s;
  s.threads = planner_->threads();
  s.seed = config_.planner.seed;
  s.phases_total = task_->goals().size();
  s.min_trunk_height_m = d->xpos[3 * trunk_body_ + 2];
  std::vector<double> planning_ms;
  const double t_start = d->time;
  const auto& final_goal = task_->goals().final_phase().position;
  std::vector<double> u(m->nu);

  for (long it = 0;; ++it) {
    const double t_plan = t_start + it * period;
    if (t_plan >= t_start + rs.duration_s - 1e-9) break;
    if (stop && stop->load()) {
      s.interrupted = true;
      break;
    }
    task_->Observe(d->qpos + trunk_qpos_, d->time);
    const auto t0 = std::chrono::steady_clock::now();
    const Plan& plan = planner_->Iterate(d->qpos, d->qvel, d->time);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    planning_ms.push_back(ms);
    plan.Evaluate(d->time, u.data());
    if (log) {
      LogRow row;
      row.time = d->time;
      row.phase = task_->goals().index();
      row.goal = task_->goals().current().position.data();
      row.qpos = d->qpos;
      row.qvel = d->qvel;
      row.ctrl = u.data();
      row.cost_nominal = planner_->nominal_cost();
      row.cost_best = planner_->best_cost();
      row.planning_ms = ms;
      log->Write(row);
    }
    const double t_next = t_start + (it + 1) * period;
    while (d->time < t_next - 1e-9) {
      plan.Evaluate(d->time, d->ctrl);
      mju_zero(d->xfrc_applied, 6 * m->nbody);
      if (push_body_ >= 0 && d->time >= rs.push.start_s &&
          d->time < rs.push.start_s + rs.push.duration_s)
        mju_copy3(d->xfrc_applied + 6 * push_body_, rs.push.force.data());
      mj_step(m, d);
    }
    s.iterations = it + 1;
    s.sim_time_s = d->time - t_start;
    const double* p = d->qpos + trunk_qpos_;
    s.final_position_error_m = std::hypot(p[0] - final_goal[0], p[1] - final_goal[1]);
    s.min_trunk_height_m = std::min(s.min_trunk_height_m, d->xpos[3 * trunk_body_ + 2]);
    if (!s.time_to_goal_s && s.final_position_error_m <= rs.success_radius)
      s.time_to_goal_s = s.sim_time_s;
    s.phases_reached = task_->goals().index() + 1;
    if (Fallen()) {
      s.fell = true;
      if (rs.stop_on_fall) break;
    }
    if (progress)
      progress(Progress{d->time, task_->goals().index(), s.phases_total, s.final_position_error_m, ms});
  }
  double sum = 0;
  for (double v : planning_ms) sum += v;
  s.planning_ms_mean = planning_ms.empty() ? 0 : sum / planning_ms.size();
  s.planning_ms_p99 = Percentile(planning_ms, 0.99);
  s.success = !s.fell && !s.interrupted && s.time_to_goal_s.has_value() &&
              s.final_position_error_m <= rs.success_radius;
  return s;
}

}  // namespace wbmppi
