#include "wbmppi/task/walk_task.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "wbmppi/config/config_error.h"

namespace wbmppi {

int ResidualSize(WalkResidual r) {
  switch (r) {
    case WalkResidual::kBasePosition:
      return 3;
    case WalkResidual::kOrientation:
    case WalkResidual::kForwardVelocity:
      return 1;
    case WalkResidual::kBoxPosition:
      return 2;
    case WalkResidual::kPushAlignment:
      return 1;
    case WalkResidual::kBodyVelocity:
      return 5;
    case WalkResidual::kJointPosition:
    case WalkResidual::kControl:
    case WalkResidual::kJointVelocity:
    case WalkResidual::kEffort:
      return kLegJoints;
  }
  return 0;
}

std::vector<WalkCostTerm> WalkTaskConfig::DefaultCosts() {
  auto term = [](WalkResidual r, Norm n, double w, std::vector<double> s = {}) {
    WalkCostTerm t;
    t.residual = r;
    t.norm = n;
    t.weight = w;
    t.scale = std::move(s);
    return t;
  };
  return {term(WalkResidual::kBasePosition, Norm::kL1, 1.0, {300, 300, 500}),
          term(WalkResidual::kOrientation, Norm::kQuadratic, 2e5),
          term(WalkResidual::kJointPosition, Norm::kQuadratic, 750),
          term(WalkResidual::kJointVelocity, Norm::kQuadratic, 0.1),
          term(WalkResidual::kForwardVelocity, Norm::kQuadratic, 1.0),
          term(WalkResidual::kBodyVelocity, Norm::kQuadratic, 1e-4),
          term(WalkResidual::kEffort, Norm::kQuadratic, 1e-3)};
}

namespace {

bool UsesResidual(const WalkTaskConfig& c, WalkResidual r) {
  for (const auto& t : c.costs)
    if (t.residual == r) return true;
  return false;
}

}  // namespace

WalkTask::WalkTask(const mjModel* m, const WalkTaskConfig& config, int max_horizon,
                   const RobotConfig& robot_config)
    : config_(config),
      gait_(config.gait),
      goals_(config.goals, {config.box_target[0], config.box_target[1]}) {
  const RobotDescription robot = RobotDescription::FromModel(m, robot_config, "walk task");
  root_qpos_ = robot.root_qpos;
  root_dof_ = robot.root_dof;
  if (robot.joints() != kLegJoints || robot.feet() != kLegs)
    throw ConfigError("walk task: the model has " + std::to_string(robot.joints()) +
                      " actuated joints and " + std::to_string(robot.feet()) +
                      " feet; the trot needs " + std::to_string(kLegs) + " legs of " +
                      std::to_string(kLegJoints / kLegs) + " joints (" +
                      std::to_string(kLegJoints) + " joint servos)");
  for (int i = 0; i < kLegJoints; ++i) {
    joint_qpos_[i] = robot.joint_qpos[i];
    joint_dof_[i] = robot.joint_dof[i];
    kp_[i] = robot.kp[i];
    kd_[i] = robot.kd[i];
  }
  if (UsesResidual(config, WalkResidual::kBoxPosition) ||
      UsesResidual(config, WalkResidual::kPushAlignment) || goals_.uses_box()) {
    const int box = mj_name2id(m, mjOBJ_BODY, config.box_body.c_str());
    const int bj = box >= 0 ? m->body_jntadr[box] : -1;
    if (bj < 0 || m->jnt_type[bj] != mjJNT_FREE)
      throw ConfigError("walk task: the box cost or a box phase needs a free body '" +
                        config.box_body + "' in the planner model (field 'task.box_body')");
    box_qpos_ = m->jnt_qposadr[bj];
  }
  // The upper leg of each leg: the second body below the root (hip, then thigh).
  for (int leg = 0; leg < kLegs; ++leg) {
    const std::vector<int>& chain = robot.legs[leg].bodies;
    thigh_body_[leg] = chain.size() >= 2 ? chain[1] : -1;
    if (config.gait.terrain_aware && thigh_body_[leg] < 0)
      throw ConfigError("walk task: terrain-aware gait needs at least two bodies in leg '" +
                        robot.legs[leg].name + "'");
  }
  if (max_horizon < 1) throw ConfigError("walk task: horizon must be positive");
  uref_.assign(max_horizon + 1, gait_.Stand());
}

std::vector<std::string> WalkTask::cost_term_names() const {
  std::vector<std::string> names;
  for (const WalkCostTerm& t : config_.costs)
    for (const auto& [name, kind] : WalkResidualNames())
      if (kind == t.residual) names.push_back(name);
  return names;
}

bool WalkTask::SetCostWeight(int term, double weight) {
  if (term < 0 || term >= static_cast<int>(config_.costs.size())) return false;
  if (!(weight >= 0) || !std::isfinite(weight)) return false;
  config_.costs[term].weight = weight;
  return true;
}

ScoringTargets WalkTask::scoring() const {
  ScoringTargets s;
  s.final_goal = {goals_.final_position()[0], goals_.final_position()[1]};
  s.box_target = {config_.box_target[0], config_.box_target[1]};
  s.phases = goals_.size();
  return s;
}

JointTargets WalkTask::Reference(double t, double v) const {
  return goals_.current().gait == GaitKind::kTrot
             ? gait_.Targets(t, v, depth_offsets_.data(), trunk_pitch_)
             : gait_.Stand();
}

void WalkTask::UpdateDepthOffsets(const mjModel* m, const mjData* d) {
  if (!config_.gait.terrain_aware) return;
  static const mjtByte kWorldGroup[mjNGROUP] = {1, 0, 0, 0, 0, 0};
  const double* xmat = d->xmat + 9 * m->body_rootid[thigh_body_[0]];
  const double heading[2] = {xmat[0], xmat[3]};  // trunk x axis, horizontal part
  const double hn = std::max(std::hypot(heading[0], heading[1]), 1e-9);
  double ground[kLegs];  // the higher of the ground under the thigh and `terrain_lookahead` ahead
  double under[kLegs];   // the ground under the thigh
  double mean = 0;
  for (int leg = 0; leg < kLegs; ++leg) {
    const double* hip = d->xpos + 3 * thigh_body_[leg];
    ground[leg] = -1e9;
    for (double ahead : {0.0, config_.gait.terrain_lookahead}) {
      const double from[3] = {hip[0] + ahead * heading[0] / hn, hip[1] + ahead * heading[1] / hn,
                              hip[2] + 0.5};
      const double down[3] = {0, 0, -1};
      int geom = -1;
      const double dist = mj_ray(m, d, from, down, kWorldGroup, 1, -1, &geom);
      const double z = dist >= 0 ? from[2] - dist : 0.0;
      if (ahead == 0.0) under[leg] = z;
      ground[leg] = std::max(ground[leg], z);
    }
    mean += ground[leg] / kLegs;
  }
  // Slope of the ground under the legs: front (FR, FL) vs rear (RR, RL) pair, over the thighs'
  // spacing along the heading. Not the look-ahead heights: those would pitch the trunk up while
  // the rear legs are still far from a step.
  const double front = 0.5 * (under[0] + under[1]), rear = 0.5 * (under[2] + under[3]);
  const double* f0 = d->xpos + 3 * thigh_body_[0];
  const double* r0 = d->xpos + 3 * thigh_body_[2];
  const double spacing =
      std::max(((f0[0] - r0[0]) * heading[0] + (f0[1] - r0[1]) * heading[1]) / hn, 1e-3);
  terrain_pitch_ = -std::atan2(front - rear, spacing);
  // Each thigh's reference height above the mean ground: the trunk at stance height over `mean`,
  // pitched with the slope when the pitch reference follows the terrain (front thighs half the
  // front-rear rise higher, rear ones lower), level otherwise.
  const double half_rise =
      config_.pitch_reference == PitchReference::kTerrain ? 0.5 * (front - rear) : 0.0;
  for (int leg = 0; leg < kLegs; ++leg)
    depth_offsets_[leg] = mean + (leg < 2 ? half_rise : -half_rise) - ground[leg];
}

double WalkTask::CommandedSpeed(double distance) const {
  const GoalPhase& p = goals_.current();
  if (p.gait != GaitKind::kTrot) return 0.0;
  if (config_.slowdown_distance <= 0) return p.speed;
  return p.speed * std::min(1.0, distance / config_.slowdown_distance);
}

void WalkTask::BeginIteration(const mjModel* model, const mjData* start, double t0, int horizon,
                              double dt) {
  goal_ = Goal(start->qpos);
  box_weight_ = goals_.current().box_weight;
  const double* p = start->qpos + root_qpos_;
  const double dx = goal_[0] - p[0];
  const double dy = goal_[1] - p[1];
  const double dxy = std::hypot(dx, dy);
  speed_ = CommandedSpeed(dxy);
  {
    const double* q = p + 3;  // ZYX Euler pitch, positive = nose down
    trunk_pitch_ = std::asin(std::clamp(2 * (q[0] * q[2] - q[3] * q[1]), -1.0, 1.0));
  }
  UpdateDepthOffsets(model, start);
  const int steps = std::min(horizon, static_cast<int>(uref_.size()) - 1);
  for (int k = 0; k <= steps; ++k) uref_[k] = Reference(t0 + k * dt, speed_);
  double pitch = 0;
  if (!have_yaw_) {
    const double* q = p + 3;
    yaw_ref_ = std::atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3]));
    have_yaw_ = true;
  }
  const double* box = box_qpos_ >= 0 ? start->qpos + box_qpos_ : nullptr;
  if (goals_.current().face == Facing::kPush && box) {
    yaw_ref_ = std::atan2(config_.box_target[1] - box[1], config_.box_target[0] - box[0]);
  } else if (dxy > config_.face_goal_distance) {
    yaw_ref_ = std::atan2(dy, dx);
    pitch = -std::atan2(goal_[2] - p[2], dxy);
  }
  if (config_.pitch_reference == PitchReference::kTerrain) pitch = terrain_pitch_;
  pitch = std::clamp(pitch, -config_.max_pitch, config_.max_pitch);
  // q_ref = yaw about z, then pitch about the new y (ZY Euler).
  const double cy = std::cos(0.5 * yaw_ref_), sy = std::sin(0.5 * yaw_ref_);
  const double cp = std::cos(0.5 * pitch), sp = std::sin(0.5 * pitch);
  quat_ref_ = {cy * cp, -sy * sp, cy * sp, sy * cp};
}

int WalkTask::Residual(WalkResidual kind, const mjData* d, int step, double* r) const {
  const double* p = d->qpos + root_qpos_;
  const double* q = p + 3;
  const double* v = d->qvel + root_dof_;  // world linear velocity, then body angular velocity
  const JointTargets& uref = uref_[step];
  switch (kind) {
    case WalkResidual::kBasePosition:
      for (int i = 0; i < 3; ++i) r[i] = p[i] - goal_[i];
      return 3;
    case WalkResidual::kOrientation: {
      const double dot =
          q[0] * quat_ref_[0] + q[1] * quat_ref_[1] + q[2] * quat_ref_[2] + q[3] * quat_ref_[3];
      r[0] = 1 - std::abs(dot);
      return 1;
    }
    case WalkResidual::kJointPosition:
      for (int i = 0; i < kLegJoints; ++i) r[i] = d->qpos[joint_qpos_[i]] - uref[i];
      return kLegJoints;
    case WalkResidual::kControl:
      for (int i = 0; i < kLegJoints; ++i) r[i] = d->ctrl[i] - uref[i];
      return kLegJoints;
    case WalkResidual::kJointVelocity:
      for (int i = 0; i < kLegJoints; ++i) r[i] = d->qvel[joint_dof_[i]];
      return kLegJoints;
    case WalkResidual::kForwardVelocity:
    case WalkResidual::kBodyVelocity: {
      double quat[4] = {q[0], q[1], q[2], q[3]};
      double vb[3];
      mju_negQuat(quat, quat);
      mju_rotVecQuat(vb, v, quat);  // world -> body
      if (kind == WalkResidual::kForwardVelocity) {
        r[0] = vb[0] - speed_;
        return 1;
      }
      r[0] = vb[1];
      r[1] = vb[2];
      for (int i = 0; i < 3; ++i) r[2 + i] = v[3 + i];
      return 5;
    }
    case WalkResidual::kEffort:
      for (int i = 0; i < kLegJoints; ++i)
        r[i] = kp_[i] * (d->ctrl[i] - d->qpos[joint_qpos_[i]]) - kd_[i] * d->qvel[joint_dof_[i]];
      return kLegJoints;
    case WalkResidual::kBoxPosition: {
      const double* b = d->qpos + box_qpos_;
      r[0] = box_weight_ * (b[0] - config_.box_target[0]);
      r[1] = box_weight_ * (b[1] - config_.box_target[1]);
      return 2;
    }
    case WalkResidual::kPushAlignment: {
      const double* b = d->qpos + box_qpos_;
      const double ux = config_.box_target[0] - b[0], uy = config_.box_target[1] - b[1];
      const double n = std::hypot(ux, uy);
      r[0] = n > 1e-9 ? box_weight_ * (ux * (p[1] - b[1]) - uy * (p[0] - b[0])) / n : 0.0;
      return 1;
    }
  }
  return 0;
}

double WalkTask::StageCost(const mjModel*, const mjData* d, int step) const {
  double r[kLegJoints];
  double cost = 0;
  for (const WalkCostTerm& term : config_.costs) {
    const int n = Residual(term.residual, d, step, r);
    cost += term.weight * ApplyNorm(term.norm, r, term.scale.empty() ? nullptr : term.scale.data(),
                                    n, term.delta);
  }
  return cost;
}

}  // namespace wbmppi
