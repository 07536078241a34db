#include "wbmppi/task/leg_terms.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "wbmppi/config/config_error.h"

namespace wbmppi {

namespace {

std::string JointName(const mjModel* m, int joint) {
  const char* n = mj_id2name(m, mjOBJ_JOINT, joint);
  return n && *n ? n : "joint " + std::to_string(joint);
}

// The leg's actuator whose joint is a hinge about the root's y axis on `body`; -1 if none.
int PitchActuator(const mjModel* m, const RobotDescription& robot, const LegDescription& leg,
                  const std::vector<double>& axis, int body) {
  for (int a : leg.actuators) {
    const int joint = robot.joint[a];
    if (m->jnt_bodyid[joint] == body && m->jnt_type[joint] == mjJNT_HINGE &&
        std::abs(axis[3 * joint + 1]) > 0.99)
      return a;
  }
  return -1;
}

// The leg's actuator on `body` whose joint is a hinge nearest the root's axis `k` (0: x, a
// roll; 2: z, a rotation), within 45 degrees of it; -1 if none.
int AxisActuator(const mjModel* m, const RobotDescription& robot, const LegDescription& leg,
                 const std::vector<double>& axis, int body, int k) {
  int best = -1;
  for (int a : leg.actuators) {
    const int joint = robot.joint[a];
    const double c = std::abs(axis[3 * joint + k]);
    if (m->jnt_bodyid[joint] == body && m->jnt_type[joint] == mjJNT_HINGE && c > std::sqrt(0.5) &&
        (best < 0 || c > std::abs(axis[3 * robot.joint[best] + k])))
      best = a;
  }
  return best;
}

// The first actuator about axis k (AxisActuator) on `from` or a body above it, below `root`; -1
// if none.
int AxisAbove(const mjModel* m, const RobotDescription& robot, const LegDescription& leg,
              const std::vector<double>& axis, int from, int root, int k) {
  for (int b = from; b > 0 && b != root; b = m->body_parentid[b]) {
    const int a = AxisActuator(m, robot, leg, axis, b, k);
    if (a >= 0) return a;
  }
  return -1;
}

// The root-frame components of the leg's rotation (z) and roll (x) hinges' axes.
void SetAxisComponents(const RobotDescription& robot, const std::vector<double>& axis, TrotLeg* l) {
  if (l->hip_yaw >= 0) l->hip_yaw_z = axis[3 * robot.joint[l->hip_yaw] + 2];
  if (l->hip_roll >= 0) l->hip_roll_x = axis[3 * robot.joint[l->hip_roll]];
  if (l->ankle_roll >= 0) l->ankle_roll_x = axis[3 * robot.joint[l->ankle_roll]];
}

// Length of a segment in the root's sagittal (x, z) plane.
double SagittalLength(const double* from, const double* to) {
  return std::hypot(to[0] - from[0], to[2] - from[2]);
}

// A leg of other than three joints, from the model's chain (TrotLeg): "" and *l filled, or why
// it cannot trot.
std::string ChainLeg(const GaitConfig& g, const mjModel* m, const RobotDescription& robot,
                     const LegDescription& leg, const std::vector<double>& axis,
                     const std::vector<double>& anchor, const std::vector<double>& foot,
                     const double* key_qpos, TrotLeg* l) {
  if (!g.home.empty())
    throw ConfigError("task.gait.home: sets three angles of a three-joint leg, and leg '" +
                      leg.name + "' has " + std::to_string(leg.actuators.size()) +
                      "; leave it empty to stand in the keyframe's pose");
  const int foot_body = m->geom_bodyid[leg.foot_geom];
  auto name = [&](int body) {
    const char* n = mj_id2name(m, mjOBJ_BODY, body);
    return std::string(n && *n ? n : "body " + std::to_string(body));
  };
  l->ankle = PitchActuator(m, robot, leg, axis, foot_body);
  const int knee_body = l->ankle >= 0 ? m->body_parentid[foot_body] : foot_body;
  const int thigh_body = m->body_parentid[knee_body];
  const int knee = PitchActuator(m, robot, leg, axis, knee_body);
  const int thigh = PitchActuator(m, robot, leg, axis, thigh_body);
  if (knee < 0)
    return "no actuated hinge about the root's y axis on its knee body '" + name(knee_body) + "'";
  if (thigh < 0)
    return "no actuated hinge about the root's y axis on its thigh body '" + name(thigh_body) + "'";
  l->actuator = {-1, thigh, knee};
  l->hip_roll = AxisAbove(m, robot, leg, axis, thigh_body, robot.root_body, 0);
  l->hip_yaw = AxisAbove(m, robot, leg, axis, thigh_body, robot.root_body, 2);
  if (l->ankle >= 0) l->ankle_roll = AxisActuator(m, robot, leg, axis, foot_body, 0);
  SetAxisComponents(robot, axis, l);
  const int jt = robot.joint[thigh], jk = robot.joint[knee];
  l->axis_sign = {axis[3 * jt + 1] > 0 ? 1.0 : -1.0, axis[3 * jk + 1] > 0 ? 1.0 : -1.0};
  const double* end = foot.data() + 3 * leg.foot_geom;
  if (l->ankle >= 0) {
    const int ja = robot.joint[l->ankle];
    l->ankle_axis_sign = axis[3 * ja + 1] > 0 ? 1.0 : -1.0;
    end = anchor.data() + 3 * ja;
  }
  l->thigh_length = g.thigh_length > 0
                        ? g.thigh_length
                        : SagittalLength(anchor.data() + 3 * jt, anchor.data() + 3 * jk);
  l->calf_length = g.calf_length > 0 ? g.calf_length : SagittalLength(anchor.data() + 3 * jk, end);
  // The knee's direction: its standing angle's sign about +y, or, standing straight, the side of
  // its range (a human knee flexes to one side only).
  const double standing = key_qpos ? l->axis_sign[1] * key_qpos[robot.joint_qpos[knee]] : 0.0;
  double side = standing;
  if (std::abs(side) < 1e-3 && m->jnt_limited[jk])
    side = l->axis_sign[1] * (m->jnt_range[2 * jk] + m->jnt_range[2 * jk + 1]);
  l->knee = side > 0 ? 1.0 : -1.0;
  if (key_qpos) {
    l->foot_pitch = l->axis_sign[0] * key_qpos[robot.joint_qpos[thigh]] + standing;
    if (l->ankle >= 0) l->foot_pitch += l->ankle_axis_sign * key_qpos[robot.joint_qpos[l->ankle]];
  }
  return "";
}

// Fills `out->legs` with every leg's trot geometry, or returns why the robot cannot trot.
std::string TrotLegs(const GaitConfig& g, const mjModel* m, const RobotDescription& robot,
                     const double* key_qpos, GaitModel* out) {
  if (robot.legs.empty()) return "the robot has no feet (robot.feet)";
  if (!g.phase_offsets.empty() && g.phase_offsets.size() != robot.legs.size())
    throw ConfigError("task.gait.phase_offsets: has " + std::to_string(g.phase_offsets.size()) +
                      " entries; the robot has " + std::to_string(robot.legs.size()) + " legs");
  // Joint axes and anchors, and foot geom centres, in the root body's frame at the model's
  // reference pose.
  mjData* d = mj_makeData(m);
  mj_kinematics(m, d);
  std::vector<double> axis(3 * m->njnt), anchor(3 * m->njnt), foot(3 * m->ngeom);
  const double* root = d->xmat + 9 * robot.root_body;
  const double* origin = d->xpos + 3 * robot.root_body;
  auto in_root = [&](const double* world, double* out) {
    double rel[3];
    mju_sub3(rel, world, origin);
    mju_mulMatTVec(out, root, rel, 3, 3);
  };
  for (int j = 0; j < m->njnt; ++j) {
    mju_mulMatTVec(axis.data() + 3 * j, root, d->xaxis + 3 * j, 3, 3);
    in_root(d->xanchor + 3 * j, anchor.data() + 3 * j);
  }
  for (int g2 = 0; g2 < m->ngeom; ++g2) in_root(d->geom_xpos + 3 * g2, foot.data() + 3 * g2);
  mj_deleteData(d);
  for (int i = 0; i < robot.feet(); ++i) {
    const LegDescription& leg = robot.legs[i];
    const std::string who = "leg '" + leg.name + "'";
    if (leg.actuators.size() != kJointsPerLeg) {
      TrotLeg l;
      const std::string why = ChainLeg(g, m, robot, leg, axis, anchor, foot, key_qpos, &l);
      if (!why.empty())
        return who + " (" + std::to_string(leg.actuators.size()) + " actuated joints): " + why;
      l.phase_offset = g.phase_offsets.empty() ? DefaultPhaseOffset(i) : g.phase_offsets[i];
      out->legs.push_back(l);
      continue;
    }
    TrotLeg l;
    for (int j = 0; j < kJointsPerLeg; ++j) l.actuator[j] = leg.actuators[j];
    for (int j = 1; j < kJointsPerLeg; ++j) {
      const int joint = robot.joint[l.actuator[j]];
      const double y = axis[3 * joint + 1];
      if (m->jnt_type[joint] != mjJNT_HINGE || std::abs(y) < 0.99)
        return who + ": joint '" + JointName(m, joint) +
               "' is not a hinge about the root's y axis (a trot leg's thigh and knee are)";
      l.axis_sign[j - 1] = y > 0 ? 1.0 : -1.0;
    }
    if (g.thigh_length == 0 || g.calf_length == 0) {
      const bool chain = static_cast<int>(leg.bodies.size()) == kJointsPerLeg &&
                         leg.foot_geom >= 0 && m->geom_bodyid[leg.foot_geom] == leg.bodies.back();
      if (!chain)
        throw ConfigError("task.gait.thigh_length / calf_length: " + who +
                          " is not a hip, thigh and knee body with the foot geom on the last; "
                          "set both lengths [m]");
    }
    if (std::abs(axis[3 * robot.joint[l.actuator[0]]]) > std::sqrt(0.5)) l.hip_roll = l.actuator[0];
    SetAxisComponents(robot, axis, &l);
    l.thigh_length =
        g.thigh_length > 0 ? g.thigh_length : mju_norm3(m->body_pos + 3 * leg.bodies[2]);
    l.calf_length = g.calf_length > 0 ? g.calf_length : mju_norm3(m->geom_pos + 3 * leg.foot_geom);
    if (key_qpos)
      l.knee = l.axis_sign[1] * key_qpos[robot.joint_qpos[l.actuator[2]]] > 0 ? 1.0 : -1.0;
    l.phase_offset = g.phase_offsets.empty() ? DefaultPhaseOffset(i) : g.phase_offsets[i];
    out->legs.push_back(l);
  }
  return "";
}

}  // namespace

GaitModel ResolveGait(const GaitConfig& g, const mjModel* m, const RobotDescription& robot,
                      const std::string& keyframe) {
  GaitModel out;
  const int key = mj_name2id(m, mjOBJ_KEY, keyframe.c_str());
  if (key < 0 && g.home.empty())
    throw ConfigError("task.gait.home: the planner model has no keyframe '" + keyframe +
                      "' (model.keyframe) to take the standing angles from; set three angles");
  const double* key_qpos = key >= 0 ? m->key_qpos + key * m->nq : nullptr;
  out.home.assign(robot.joints(), 0.0);
  if (key_qpos)
    for (int i = 0; i < robot.joints(); ++i) out.home[i] = key_qpos[robot.joint_qpos[i]];
  out.no_trot = TrotLegs(g, m, robot, key_qpos, &out);
  if (!out.no_trot.empty()) {
    out.legs.clear();
    if (!g.home.empty())
      throw ConfigError(
          "task.gait.home: sets the angles of trot legs, and the robot cannot trot (" +
          out.no_trot + "); leave it empty to stand in the keyframe's pose");
  }
  for (TrotLeg& l : out.legs) {
    if (!g.home.empty()) {  // three-joint legs only: ChainLeg refuses a home
      const double mirror = l.knee < 0 ? 1.0 : -1.0;
      out.home[l.actuator[0]] = g.home[0];
      out.home[l.actuator[1]] = l.axis_sign[0] * mirror * g.home[1];
      out.home[l.actuator[2]] = l.axis_sign[1] * mirror * g.home[2];
    }
    l.stance_height = g.stance_height > 0 ? g.stance_height
                                          : LegFk(l.axis_sign[0] * out.home[l.actuator[1]],
                                                  l.axis_sign[1] * out.home[l.actuator[2]],
                                                  l.thigh_length, l.calf_length)[1];
  }
  return out;
}

LegTerms::LegTerms(const mjModel* m, const RobotDescription& robot, const GaitConfig& gait,
                   const std::string& keyframe, int max_horizon)
    : gait_(gait, ResolveGait(gait, m, robot, keyframe)), joints_(robot.joints()) {
  for (int i = 0; i < joints_; ++i) {
    joint_qpos_[i] = robot.joint_qpos[i];
    joint_dof_[i] = robot.joint_dof[i];
    kp_[i] = robot.kp[i];
    kd_[i] = robot.kd[i];
    servo_[i] = robot.servo[i];
    torque_per_ctrl_[i] = robot.torque_per_ctrl[i];
  }
  uref_.assign(max_horizon + 1, gait_.Stand());
  stand_ = gait_.Stand();
  feet_ = robot.feet();
  std::array<double, kMaxFeet> none;
  none.fill(std::nan(""));
  lift_.assign(max_horizon + 1, none);
  const int key = mj_name2id(m, mjOBJ_KEY, keyframe.c_str());
  mjData* d = mj_makeData(m);
  if (key >= 0) mj_resetDataKeyframe(m, d, key);
  mj_kinematics(m, d);
  for (int f = 0; f < feet_; ++f) {
    foot_geom_[f] = robot.legs[f].foot_geom;
    foot_rest_[f] = d->geom_xpos[3 * foot_geom_[f] + 2];
  }
  mj_deleteData(d);
}

JointTargets LegTerms::Reference(bool trot, double t, double v, const double* depth_offsets,
                                 double root_pitch, double lateral, double yaw_rate) const {
  return trot ? gait_.Targets(t, v, depth_offsets, root_pitch, lateral, yaw_rate) : gait_.Stand();
}

void LegTerms::Prepare(bool trot, double t0, int horizon, double dt, double speed,
                       const double* depth_offsets, double root_pitch, double lateral,
                       double yaw_rate) {
  const int steps = std::min(horizon, static_cast<int>(uref_.size()) - 1);
  const bool swing = trot && gait_.legs() == feet_;
  for (int k = 0; k <= steps; ++k) {
    const double t = t0 + k * dt;
    uref_[k] = Reference(trot, t, speed, depth_offsets, root_pitch, lateral, yaw_rate);
    for (int f = 0; f < feet_; ++f)
      lift_[k][f] = swing && !gait_.InStance(f, t) ? gait_.SwingLift(f, t) : std::nan("");
  }
}

bool LegTerms::controls_are_targets() const {
  for (int i = 0; i < joints_; ++i)
    if (!servo_[i]) return false;
  return true;
}

int LegTerms::Residual(WalkResidual kind, const mjData* d, int step, double* r) const {
  const JointTargets& uref = uref_[step];
  switch (kind) {
    case WalkResidual::kJointPosition:
      for (int i = 0; i < joints_; ++i) r[i] = d->qpos[joint_qpos_[i]] - uref[i];
      return joints_;
    case WalkResidual::kControl:
      for (int i = 0; i < joints_; ++i) r[i] = d->ctrl[i] - uref[i];
      return joints_;
    case WalkResidual::kJointVelocity:
      for (int i = 0; i < joints_; ++i) r[i] = d->qvel[joint_dof_[i]];
      return joints_;
    case WalkResidual::kPosture:
      for (int i = 0; i < joints_; ++i) r[i] = d->qpos[joint_qpos_[i]] - stand_[i];
      return joints_;
    case WalkResidual::kEffort:
      for (int i = 0; i < joints_; ++i)
        r[i] = servo_[i] ? kp_[i] * (d->ctrl[i] - d->qpos[joint_qpos_[i]]) -
                               kd_[i] * d->qvel[joint_dof_[i]]
                         : torque_per_ctrl_[i] * d->ctrl[i];
      return joints_;
    case WalkResidual::kJointAcceleration:
      for (int i = 0; i < joints_; ++i) r[i] = d->qacc[joint_dof_[i]];
      return joints_;
    case WalkResidual::kFootClearance:
      for (int f = 0; f < feet_; ++f) {
        const double lift = lift_[step][f];
        r[f] = std::isnan(lift) ? 0.0 : d->geom_xpos[3 * foot_geom_[f] + 2] - foot_rest_[f] - lift;
      }
      return feet_;
    default:
      return 0;
  }
}

}  // namespace wbmppi
