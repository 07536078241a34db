#include "wbmppi/task/leg_terms.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "wbmppi/config/config_error.h"

namespace wbmppi {

namespace {

// The same value for every leg, or a ConfigError naming the gait field to set.
double Agreed(const std::vector<double>& per_leg, const std::string& field) {
  for (double x : per_leg)
    if (std::abs(x - per_leg[0]) > 1e-9)
      throw ConfigError("task.gait." + field + ": the legs of the model differ (" +
                        std::to_string(per_leg[0]) + " vs " + std::to_string(x) +
                        "); set the field explicitly");
  return per_leg[0];
}

}  // namespace

GaitConfig ResolveGait(GaitConfig g, const mjModel* m, const RobotDescription& robot,
                       const std::string& keyframe) {
  if (g.thigh_length == 0 || g.calf_length == 0) {
    std::vector<double> thigh, calf;
    for (const LegDescription& leg : robot.legs) {
      const bool chain = static_cast<int>(leg.bodies.size()) == kJointsPerLeg &&
                         leg.foot_geom >= 0 && m->geom_bodyid[leg.foot_geom] == leg.bodies.back();
      if (!chain)
        throw ConfigError("task.gait.thigh_length / calf_length: leg '" + leg.name +
                          "' is not a hip, thigh and knee body with the foot geom on the last; "
                          "set both lengths [m]");
      thigh.push_back(mju_norm3(m->body_pos + 3 * leg.bodies[2]));
      calf.push_back(mju_norm3(m->geom_pos + 3 * leg.foot_geom));
    }
    if (g.thigh_length == 0) g.thigh_length = Agreed(thigh, "thigh_length");
    if (g.calf_length == 0) g.calf_length = Agreed(calf, "calf_length");
  }
  if (g.home.empty()) {
    const int key = mj_name2id(m, mjOBJ_KEY, keyframe.c_str());
    if (key < 0)
      throw ConfigError("task.gait.home: the planner model has no keyframe '" + keyframe +
                        "' (model.keyframe) to take the standing angles from; set three angles");
    const double* q = m->key_qpos + key * m->nq;
    for (int j = 0; j < kJointsPerLeg; ++j) {
      std::vector<double> per_leg;
      for (int leg = 0; leg < kLegs; ++leg)
        per_leg.push_back(q[robot.joint_qpos[kJointsPerLeg * leg + j]]);
      g.home.push_back(Agreed(per_leg, "home"));
    }
  }
  if (g.stance_height == 0)
    g.stance_height = LegFk(g.home[1], g.home[2], g.thigh_length, g.calf_length)[1];
  return g;
}

LegTerms::LegTerms(const mjModel* m, const RobotDescription& robot, const GaitConfig& gait,
                   const std::string& keyframe, int max_horizon)
    : gait_(ResolveGait(gait, m, robot, keyframe)) {
  for (int i = 0; i < kLegJoints; ++i) {
    joint_qpos_[i] = robot.joint_qpos[i];
    joint_dof_[i] = robot.joint_dof[i];
    kp_[i] = robot.kp[i];
    kd_[i] = robot.kd[i];
  }
  uref_.assign(max_horizon + 1, gait_.Stand());
  stand_ = gait_.Stand();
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
    case WalkResidual::kPosture:
      for (int i = 0; i < kLegJoints; ++i) r[i] = d->qpos[joint_qpos_[i]] - stand_[i];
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
