#include "wbmppi/loop/estimation_loop.h"

#include <algorithm>
#include <cmath>

namespace wbmppi {

EstimationLoop::EstimationLoop(const mjModel* plant, const RobotDescription& plant_robot,
                               const mjModel* planner, const RobotDescription& planner_robot,
                               const StateMap& to_planner, const EstimatorConfig& config,
                               const mjData* initial)
    : sensors_(plant, config.sensors, plant_robot),
      estimator_(planner, config, planner_robot),
      layout_(planner_robot),
      truth_layout_(plant_robot),
      qpos_(planner->nq),
      qvel_(planner->nv) {
  to_planner.Map(initial->qpos, initial->qvel, qpos_.data(), qvel_.data());
  estimator_.Reset(qpos_.data());
  estimator_.State(qpos_.data(), qvel_.data());
}

void EstimationLoop::AfterStep(const mjModel* plant, const mjData* truth) {
  sensors_.Sample(plant, truth, &sample_);
  estimator_.Update(sample_, plant->opt.timestep);
  estimator_.State(qpos_.data(), qvel_.data());
  AddErrors(truth);
}

void EstimationLoop::RootState(double* out) const {
  for (int i = 0; i < 7; ++i) out[i] = qpos_[layout_.root_qpos + i];
  for (int i = 0; i < 3; ++i) out[7 + i] = qvel_[layout_.root_dof + i];
}

void EstimationLoop::AddErrors(const mjData* truth) {
  const double* ep = qpos_.data() + layout_.root_qpos;
  const double* ev = qvel_.data() + layout_.root_dof;
  const double* tp = truth->qpos + truth_layout_.root_qpos;
  const double* tv = truth->qvel + truth_layout_.root_dof;
  double dp = 0, dv = 0, dw = 0, dq = 0;
  for (int i = 0; i < 3; ++i) {
    dp += std::pow(ep[i] - tp[i], 2);
    dv += std::pow(ev[i] - tv[i], 2);
    dw += std::pow(ev[3 + i] - tv[3 + i], 2);
  }
  double qe[4], qt[4] = {tp[3], -tp[4], -tp[5], -tp[6]};
  mju_mulQuat(qe, qt, ep + 3);
  const double angle =
      2 * std::atan2(std::sqrt(qe[1] * qe[1] + qe[2] * qe[2] + qe[3] * qe[3]), std::abs(qe[0]));
  const double joints = static_cast<double>(layout_.joint_dof.size());
  for (int i = 0; i < layout_.joints(); ++i)
    dq +=
        std::pow(qvel_[layout_.joint_dof[i]] - truth->qvel[truth_layout_.joint_dof[i]], 2) / joints;
  sum_p_ += dp;
  sum_v_ += dv;
  sum_w_ += dw;
  sum_a_ += angle * angle;
  sum_q_ += dq;
  max_p_ = std::max(max_p_, std::sqrt(dp));
  ++n_;
  if (layout_.object_qpos < 0 || truth_layout_.object_qpos < 0) return;
  const int coords = std::min(layout_.object_coords, truth_layout_.object_coords);
  const double* eo = qpos_.data() + layout_.object_qpos;
  const double* to = truth->qpos + truth_layout_.object_qpos;
  const double* eov = qvel_.data() + layout_.object_dof;
  const double* tov = truth->qvel + truth_layout_.object_dof;
  for (int i = 0; i < coords; ++i) {
    sum_object_p_ += std::pow(eo[i] - to[i], 2);
    sum_object_v_ += std::pow(eov[i] - tov[i], 2);
  }
  if (layout_.object_coords == 3 && truth_layout_.object_coords == 3) {
    // A free joint's angular velocity is in its body's frame: both into the world's.
    double ew[3], tw[3];
    mju_rotVecQuat(ew, eov + 3, eo + 3);
    mju_rotVecQuat(tw, tov + 3, to + 3);
    for (int i = 0; i < 3; ++i) sum_object_w_ += std::pow(ew[i] - tw[i], 2);
  }
}

EstimationStats EstimationLoop::Stats() const {
  EstimationStats s;
  const double n = std::max(1L, n_);
  s.position_rms_m = std::sqrt(sum_p_ / n);
  s.attitude_rms_deg = std::sqrt(sum_a_ / n) * 180 / M_PI;
  s.linear_velocity_rms_mps = std::sqrt(sum_v_ / n);
  s.angular_velocity_rms_radps = std::sqrt(sum_w_ / n);
  s.joint_velocity_rms_radps = std::sqrt(sum_q_ / n);
  s.position_max_m = max_p_;
  s.rejected_measurements = estimator_.rejected();
  s.has_object = layout_.object_qpos >= 0 && truth_layout_.object_qpos >= 0;
  s.object_position_rms_m = std::sqrt(sum_object_p_ / n);
  s.object_velocity_rms_mps = std::sqrt(sum_object_v_ / n);
  s.object_angular_velocity_rms_radps = std::sqrt(sum_object_w_ / n);
  return s;
}

}  // namespace wbmppi
