#include "wbmppi/task/walk_task.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "wbmppi/config/config_error.h"
#include "wbmppi/robot/model_names.h"

namespace wbmppi {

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

const bool kWalkRegistered = RegisterTaskKind("walk", [](const TaskSetup& s) {
  return std::make_unique<WalkTask>(s.model, *s.config, s.max_horizon, *s.robot, s.keyframe);
});

bool UsesBoxTerms(const WalkTaskConfig& c) {
  for (const auto& t : c.costs)
    if (TermSetOf(t.residual) == TermSet::kBox) return true;
  return false;
}

// The robot description, checked against what the terms need.
RobotDescription CheckedRobot(const mjModel* m, const RobotConfig& robot_config, int max_horizon) {
  RobotDescription robot = RobotDescription::FromModel(m, robot_config, "walk task");
  robot.RequireFloating("walk task",
                        "task.kind 'walk' (its root pose and velocity terms; for a fixed base, "
                        "task.kind 'manipulation')");
  if (max_horizon < 1) throw ConfigError("walk task: horizon must be positive");
  return robot;
}

}  // namespace

WalkTask::WalkTask(const mjModel* m, const WalkTaskConfig& config, int max_horizon,
                   const RobotConfig& robot_config, const std::string& keyframe)
    : WalkTask(m, config, max_horizon, CheckedRobot(m, robot_config, max_horizon), keyframe) {}

WalkTask::WalkTask(const mjModel* m, const WalkTaskConfig& config, int max_horizon,
                   const RobotDescription& robot, const std::string& keyframe)
    : config_(config),
      goals_(config.goals, {config.box_target[0], config.box_target[1]}),
      root_qpos_(robot.root_qpos),
      root_dof_(robot.root_dof),
      body_(robot.root_qpos, robot.root_dof, config.face_goal_distance, config.max_pitch,
            robot.root_body, robot.foot_geoms(), m),
      legs_(m, robot, config.gait, keyframe, max_horizon) {
  if (UsesBoxTerms(config) || goals_.uses_box())
    box_.emplace(m, config.box_body,
                 std::array<double, 2>{config.box_target[0], config.box_target[1]},
                 config.object_deceleration);
  for (size_t i = 0; i < config.goals.size(); ++i)
    if (config.goals[i].gait == GaitKind::kTrot && legs_.gait().legs() == 0)
      throw ConfigError("field 'task.goals[" + std::to_string(i) +
                        "].gait': 'trot' needs a robot that can trot, and this one cannot: " +
                        legs_.gait().model().no_trot + " (use gait: stand)");
  for (size_t i = 0; i < config.costs.size(); ++i) {
    const WalkCostTerm& t = config.costs[i];
    const std::string field = "field 'task.costs[" + std::to_string(i) + "]";
    const int n = ResidualSize(t.residual);
    const int size = ResidualSize(t.residual, robot.joints(), robot.feet());
    if (n < 0 && !t.scale.empty() && static_cast<int>(t.scale.size()) != size)
      throw ConfigError(field + ".scale': has " + std::to_string(t.scale.size()) +
                        " entries; allowed 0 or " + std::to_string(size) + " (one per " +
                        (n == kPerJoint ? "actuated joint" : "foot") + " of the robot)");
    if (t.residual == WalkResidual::kBoxRestPosition && config.object_deceleration <= 0)
      throw ConfigError(field +
                        ".residual': 'box_rest_position' needs the object's deceleration: "
                        "field 'task.object_deceleration' is 0; allowed (0, 1000] m/s^2");
    if ((t.residual == WalkResidual::kComOverFeet || t.residual == WalkResidual::kCapturePoint) &&
        robot.feet() == 0)
      throw ConfigError(
          field + ".residual': '" +
          (t.residual == WalkResidual::kComOverFeet ? "com_over_feet" : "capture_point") +
          "' needs feet, and the robot has none (robot.feet)");
    if (t.residual == WalkResidual::kFootClearance && legs_.gait().legs() == 0)
      throw ConfigError(field +
                        ".residual': 'foot_clearance' follows the trot's swing, and this "
                        "robot cannot trot: " +
                        legs_.gait().model().no_trot);
    int site = -1;
    if (t.residual == WalkResidual::kBodyPosition) {
      site = mj_name2id(m, mjOBJ_BODY, t.body.c_str());
      if (site < 0)
        throw ConfigError(field + ".body': the model has no body '" + t.body +
                          "' (bodies: " + ModelNames(m, mjOBJ_BODY, m->nbody) + ")");
    } else if (TermSetOf(t.residual) == TermSet::kSite) {
      site = mj_name2id(m, mjOBJ_SITE, t.site.c_str());
      if (site < 0)
        throw ConfigError(field + ".site': the model has no site '" + t.site +
                          "' (sites: " + ModelNames(m, mjOBJ_SITE, m->nsite) + ")");
    }
    for (int phase : t.phases)
      if (phase < 0 || phase >= static_cast<int>(config.goals.size()))
        throw ConfigError(field + ".phases': phase " + std::to_string(phase) +
                          " does not exist; allowed 0 to " +
                          std::to_string(config.goals.size() - 1) + " (indices into task.goals)");
    term_site_.push_back(site);
    term_set_.push_back(TermSetOf(t.residual));
  }
  term_on_.resize(config.costs.size());
  SelectPhaseTerms();
  if (config.gait.terrain_aware) {
    // The upper leg of each leg: the second body below the root (hip, then thigh).
    std::vector<int> thigh(robot.feet());
    for (int leg = 0; leg < robot.feet(); ++leg) {
      const std::vector<int>& chain = robot.legs[leg].bodies;
      if (chain.size() < 2)
        throw ConfigError("walk task: terrain-aware gait needs at least two bodies in leg '" +
                          robot.legs[leg].name + "'");
      thigh[leg] = chain[1];
    }
    terrain_.emplace(thigh, config.gait.terrain_lookahead,
                     config.pitch_reference == PitchReference::kTerrain);
  }
}

std::vector<std::string> WalkTask::cost_term_names() const {
  return CostTermNames(config_.costs, WalkResidualNames());
}

bool WalkTask::SetCostWeight(int term, double weight) {
  return SetCostTermWeight(config_.costs, term, weight);
}

ScoringTargets WalkTask::scoring() const {
  ScoringTargets s;
  s.final_goal = {goals_.final_position()[0], goals_.final_position()[1]};
  s.box_target = {config_.box_target[0], config_.box_target[1]};
  s.phases = goals_.size();
  return s;
}

JointTargets WalkTask::Reference(double t, double v) const {
  return legs_.Reference(goals_.current().gait == GaitKind::kTrot, t, v, depth_offsets().data(),
                         root_pitch_, lateral_, yaw_rate_);
}

double WalkTask::CommandedSpeed(double distance, double object_distance) const {
  const GoalPhase& p = goals_.current();
  if (p.gait != GaitKind::kTrot || goals_.holding_to_settle()) return 0.0;
  double speed = p.speed;
  if (config_.slowdown_distance > 0) speed *= std::min(1.0, distance / config_.slowdown_distance);
  if (config_.object_slowdown_distance > 0 && p.done_when == DoneWhen::kBox)
    speed *= std::min(1.0, object_distance / config_.object_slowdown_distance);
  return speed;
}

void WalkTask::SelectPhaseTerms() {
  for (size_t i = 0; i < config_.costs.size(); ++i)
    term_on_[i] = config_.costs[i].CountsIn(goals_.index());
}

void WalkTask::BeginIteration(const mjModel* model, const mjData* start, double t0, int horizon,
                              double dt) {
  const std::array<double, 3> goal = Goal(start->qpos);
  const GoalPhase& phase = goals_.current();
  const double* p = start->qpos + root_qpos_;
  double object_distance = kInf;
  if (box_) {
    const double* b = box_->Pose(start->qpos);
    object_distance = std::hypot(b[0] - box_->target()[0], b[1] - box_->target()[1]);
  }
  const double speed = CommandedSpeed(std::hypot(goal[0] - p[0], goal[1] - p[1]), object_distance);
  if (box_) box_->Prepare(phase.box_weight, speed);
  root_pitch_ = BodyTerms::Pitch(p + 3);
  if (terrain_) terrain_->Update(model, start);
  SelectPhaseTerms();
  const bool trot = phase.gait == GaitKind::kTrot;
  const double yaw = BodyTerms::Yaw(p + 3);
  double forward = speed, side = 0;  // commanded velocity in the root's frame [m/s]
  if (trot && config_.step_toward_goal) {
    const double dx = goal[0] - p[0], dy = goal[1] - p[1], d = std::hypot(dx, dy);
    if (d > 1e-9) {
      forward = speed * (std::cos(yaw) * dx + std::sin(yaw) * dy) / d;
      side = speed * (-std::sin(yaw) * dx + std::cos(yaw) * dy) / d;
    }
  }
  double yaw_to_face = 0;  // a yaw fixed by the phase, else the goal's direction
  const double* fixed_yaw = nullptr;
  if (phase.face == Facing::kHeading) {
    yaw_to_face = phase.heading_rad();
    fixed_yaw = &yaw_to_face;
  } else if (phase.face == Facing::kPush && box_) {
    yaw_to_face = box_->PushYaw(start->qpos);
    fixed_yaw = &yaw_to_face;
  }
  const double slope = terrain_pitch();
  body_.Prepare(start->qpos, goal, forward, fixed_yaw,
                config_.pitch_reference == PitchReference::kTerrain ? &slope : nullptr,
                trot || !config_.stand_holds_yaw, side);
  double leg_speed = forward;
  lateral_ = side;
  if (trot && (config_.gait.speed_feedback > 0 || config_.gait.lateral_feedback > 0)) {
    double vb[3];
    BodyTerms::BodyLinearVelocity(p + 3, start->qvel + root_dof_, vb);
    leg_speed += config_.gait.speed_feedback * (vb[0] - forward);
    lateral_ += config_.gait.lateral_feedback * (vb[1] - side);
  }
  yaw_rate_ = 0;
  if (trot && config_.gait.turn_gain > 0) {  // toward the heading the body terms hold
    const double error = std::remainder(body_.yaw_reference() - yaw, 2 * M_PI);
    yaw_rate_ = std::clamp(config_.gait.turn_gain * error, -config_.gait.max_turn_rate,
                           config_.gait.max_turn_rate);
  }
  legs_.Prepare(trot, t0, horizon, dt, leg_speed, depth_offsets().data(), root_pitch_, lateral_,
                yaw_rate_);
}

void WalkTask::ReferenceControl(int step, double* u) const {
  const JointTargets& r = legs_.reference(step);
  std::copy(r.begin(), r.begin() + legs_.joints(), u);
}

int WalkTask::Residual(WalkResidual kind, const mjData* d, int step, double* r) const {
  switch (TermSetOf(kind)) {
    case TermSet::kBody:
      return body_.Residual(kind, d, r);
    case TermSet::kLegs:
      return legs_.Residual(kind, d, step, r);
    case TermSet::kBox:
      return box_->Residual(kind, d, d->qpos + root_qpos_, r);
    case TermSet::kSite:
      return 0;  // StageCost evaluates site terms with their site and target
  }
  return 0;
}

double WalkTask::StageCost(const mjModel*, const mjData* d, int step) const {
  double r[kMaxJoints];
  double cost = 0;
  for (size_t i = 0; i < config_.costs.size(); ++i) {
    if (!term_on_[i]) continue;
    const WalkCostTerm& term = config_.costs[i];
    int n = 0;
    switch (term_set_[i]) {
      case TermSet::kBody:
        n = body_.Residual(term.residual, d, r);
        break;
      case TermSet::kLegs:
        n = legs_.Residual(term.residual, d, step, r);
        break;
      case TermSet::kBox:
        n = box_->Residual(term.residual, d, d->qpos + root_qpos_, r);
        break;
      case TermSet::kSite:
        n = SiteResidual(term.residual, term_site_[i], term.target.data(), d, r);
        break;
    }
    cost += term.weight * ApplyNorm(term.norm, r, term.scale.empty() ? nullptr : term.scale.data(),
                                    n, term.delta);
  }
  return cost;
}

}  // namespace wbmppi
