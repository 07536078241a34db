#include "wbmppi/task/leg_terms.h"

#include <algorithm>

namespace wbmppi {

LegTerms::LegTerms(const RobotDescription& robot, const GaitConfig& gait, int max_horizon)
    : gait_(gait) {
  for (int i = 0; i < kLegJoints; ++i) {
    joint_qpos_[i] = robot.joint_qpos[i];
    joint_dof_[i] = robot.joint_dof[i];
    kp_[i] = robot.kp[i];
    kd_[i] = robot.kd[i];
  }
  uref_.assign(max_horizon + 1, gait_.Stand());
}

JointTargets LegTerms::Reference(bool trot, double t, double v, const double* depth_offsets,
                                 double trunk_pitch) const {
  return trot ? gait_.Targets(t, v, depth_offsets, trunk_pitch) : gait_.Stand();
}

void LegTerms::Prepare(bool trot, double t0, int horizon, double dt, double speed,
                       const double* depth_offsets, double trunk_pitch) {
  const int steps = std::min(horizon, static_cast<int>(uref_.size()) - 1);
  for (int k = 0; k <= steps; ++k)
    uref_[k] = Reference(trot, t0 + k * dt, speed, depth_offsets, trunk_pitch);
}

int LegTerms::Residual(WalkResidual kind, const mjData* d, int step, double* r) const {
  const JointTargets& uref = uref_[step];
  switch (kind) {
    case WalkResidual::kJointPosition:
      for (int i = 0; i < kLegJoints; ++i) r[i] = d->qpos[joint_qpos_[i]] - uref[i];
      return kLegJoints;
    case WalkResidual::kControl:
      for (int i = 0; i < kLegJoints; ++i) r[i] = d->ctrl[i] - uref[i];
      return kLegJoints;
    case WalkResidual::kJointVelocity:
      for (int i = 0; i < kLegJoints; ++i) r[i] = d->qvel[joint_dof_[i]];
      return kLegJoints;
    case WalkResidual::kEffort:
      for (int i = 0; i < kLegJoints; ++i)
        r[i] = kp_[i] * (d->ctrl[i] - d->qpos[joint_qpos_[i]]) - kd_[i] * d->qvel[joint_dof_[i]];
      return kLegJoints;
    default:
      return 0;
  }
}

}  // namespace wbmppi
