#include "wbmppi/loop/epoch_planner.h"

#include <chrono>

namespace wbmppi {

void EpochPlanner::set_compensation(const CompensationConfig& c, const mjModel* model, double dt) {
  compensation_ = c;
  predictor_ = c.enabled ? std::make_unique<StatePredictor>(model, c.step_s(dt)) : nullptr;
}

bool EpochPlanner::Plan(const StateSample& x, double measured_latency_s, PlanSample* out) {
  if (x.epoch == 0) return false;
  const auto a = std::chrono::steady_clock::now();
  if (x.epoch != epoch_) {
    if (!x.q_init.empty()) planner_->ResetPlan(x.q_init.data(), x.time);
    epoch_ = x.epoch;
  }
  double ahead = 0;  // plan from where the robot will be when this plan acts
  if (predictor_) {
    ahead = compensation_.given_ahead_s();
    if (compensation_.measure_latency && measured_latency_s > 0) ahead += measured_latency_s;
  }
  ahead_s_ = ahead;
  PlanStepAhead(predictor_.get(), ahead, task_, *planner_, x.qpos.data(), x.qvel.data(), x.time,
                out);
  out->epoch = epoch_;
  out->state_time = x.time;
  out->planning_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count();
  return true;
}

}  // namespace wbmppi
