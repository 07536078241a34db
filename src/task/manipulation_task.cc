#include "wbmppi/task/manipulation_task.h"

#include <cmath>
#include <memory>

#include "wbmppi/config/config_error.h"
#include "wbmppi/robot/model_names.h"
#include "wbmppi/robot/mujoco_handles.h"

namespace wbmppi {

namespace {

const bool kManipulationRegistered = RegisterTaskKind<ManipulationTaskConfig>(
    "manipulation", [](const TaskSetup& s, const ManipulationTaskConfig& c) {
      return std::make_unique<ManipulationTask>(s.model, c, *s.robot, s.keyframe);
    });

const std::string kField = "field 'task.manipulation.";

GoalPhase OnlyPhase(const ManipulationTaskConfig& c) {
  GoalPhase p;
  p.position = {c.target[0], c.target[1], 0.0};
  p.gait = GaitKind::kStand;
  p.threshold = c.threshold;
  p.done_when = c.object.empty() ? DoneWhen::kRobot : DoneWhen::kBox;
  return p;
}

}  // namespace

std::vector<ManipulationCostTerm> ManipulationTaskConfig::DefaultCosts() {
  auto term = [](ManipulationResidual r, double w) {
    ManipulationCostTerm t;
    t.residual = r;
    t.weight = w;
    return t;
  };
  return {term(ManipulationResidual::kObjectPosition, 1000),
          term(ManipulationResidual::kPushPoint, 300), term(ManipulationResidual::kPosture, 1),
          term(ManipulationResidual::kJointVelocity, 0.1)};
}

int ManipulationResidualSize(ManipulationResidual r, int joints) {
  switch (r) {
    case ManipulationResidual::kObjectPosition:
    case ManipulationResidual::kObjectVelocity:
      return 2;
    case ManipulationResidual::kObjectOrientation:
    case ManipulationResidual::kPushPoint:
    case ManipulationResidual::kEffectorPosition:
      return 3;
    case ManipulationResidual::kPosture:
    case ManipulationResidual::kJointVelocity:
    case ManipulationResidual::kEffort:
      return joints;
  }
  return 0;
}

bool UsesObject(ManipulationResidual r) {
  return r == ManipulationResidual::kObjectPosition || r == ManipulationResidual::kObjectVelocity ||
         r == ManipulationResidual::kObjectOrientation || r == ManipulationResidual::kPushPoint;
}

ManipulationTask::ManipulationTask(const mjModel* m, const ManipulationTaskConfig& config,
                                   const RobotConfig& robot, const std::string& keyframe)
    : config_(config),
      robot_(RobotDescription::FromModel(m, robot, "manipulation task", config.object)),
      goals_({OnlyPhase(config)}, {config.target[0], config.target[1]}) {
  if (config.effector.empty())
    throw ConfigError(kField + "effector': is required (an MJCF site; the model has: " +
                      ModelNames(m, mjOBJ_SITE, m->nsite) + ")");
  effector_ = mj_name2id(m, mjOBJ_SITE, config.effector.c_str());
  if (effector_ < 0)
    throw ConfigError(kField + "effector': the model has no site '" + config.effector +
                      "' (sites: " + ModelNames(m, mjOBJ_SITE, m->nsite) + ")");
  if (!config.object.empty()) {
    if (robot_.object_coords != 3)
      throw ConfigError(kField + "object': '" + config.object +
                        "' is not a free body of the planner model");
    object_qpos_ = robot_.object_qpos;
    object_dof_ = robot_.object_dof;
  }
  for (std::size_t i = 0; i < config_.costs.size(); ++i) {
    ManipulationCostTerm& t = config_.costs[i];
    const std::string field = "field 'task.manipulation.costs[" + std::to_string(i) + "].";
    if (UsesObject(t.residual) && object_qpos_ < 0)
      throw ConfigError(field + "residual': needs the object (task.manipulation.object)");
    const int n = ManipulationResidualSize(t.residual, robot_.joints());
    if (!t.scale.empty() && static_cast<int>(t.scale.size()) != n)
      throw ConfigError(field + "scale': has " + std::to_string(t.scale.size()) +
                        " entries; allowed 0 or " + std::to_string(n));
    if (t.residual == ManipulationResidual::kObjectOrientation) mju_normalize4(t.target.data());
  }
  // The posture reference and the root's place: the keyframe (qpos0 without one).
  DataPtr d(mj_makeData(m));
  const int key = mj_name2id(m, mjOBJ_KEY, keyframe.c_str());
  if (key >= 0) mj_resetDataKeyframe(m, d.get(), key);
  mj_kinematics(m, d.get());
  for (int i = 0; i < robot_.joints(); ++i) home_.push_back(d->qpos[robot_.joint_qpos[i]]);
  for (int i = 0; i < m->nu; ++i) gear_.push_back(m->actuator_gear[6 * i]);
  mju_copy3(base_.data(), d->xpos + 3 * robot_.root_body);
}

void ManipulationTask::Observe(const double* qpos, double t) {
  const double* root = robot_.floating() ? qpos + robot_.root_qpos : base_.data();
  goals_.Update(root, object_qpos_ >= 0 ? qpos + object_qpos_ : nullptr, t);
}

std::array<double, 3> ManipulationTask::Goal(const double* qpos) const {
  return {config_.target[0], config_.target[1],
          object_qpos_ >= 0 ? qpos[object_qpos_ + 2] : base_[2]};
}

std::vector<std::string> ManipulationTask::cost_term_names() const {
  std::vector<std::string> names;
  for (const ManipulationCostTerm& t : config_.costs)
    for (const auto& [name, kind] : ManipulationResidualNames())
      if (kind == t.residual) names.push_back(name);
  return names;
}

bool ManipulationTask::SetCostWeight(int term, double weight) {
  if (term < 0 || term >= static_cast<int>(config_.costs.size())) return false;
  if (!(weight >= 0) || !std::isfinite(weight)) return false;
  config_.costs[term].weight = weight;
  return true;
}

ScoringTargets ManipulationTask::scoring() const {
  ScoringTargets s;
  s.final_goal = {config_.target[0], config_.target[1]};
  s.box_target = s.final_goal;
  s.phases = 1;
  return s;
}

void ManipulationTask::BeginIteration(const mjModel*, const mjData* start, double, int, double) {
  if (object_qpos_ < 0) return;
  const double* o = start->qpos + object_qpos_;
  const double dx = config_.target[0] - o[0], dy = config_.target[1] - o[1];
  const double n = std::hypot(dx, dy);
  if (n > 1e-6) push_dir_ = {dx / n, dy / n};  // at the target: keep the last direction
}

int ManipulationTask::Residual(ManipulationResidual kind, const mjData* d, const double* target,
                               double* r) const {
  const double* o = object_qpos_ >= 0 ? d->qpos + object_qpos_ : nullptr;
  const double* e = d->site_xpos + 3 * effector_;
  switch (kind) {
    case ManipulationResidual::kObjectPosition:
      r[0] = o[0] - config_.target[0];
      r[1] = o[1] - config_.target[1];
      return 2;
    case ManipulationResidual::kObjectVelocity:
      r[0] = d->qvel[object_dof_];
      r[1] = d->qvel[object_dof_ + 1];
      return 2;
    case ManipulationResidual::kObjectOrientation:
      mju_subQuat(r, o + 3, target);
      return 3;
    case ManipulationResidual::kPushPoint:
      r[0] = e[0] - (o[0] - config_.standoff * push_dir_[0]);
      r[1] = e[1] - (o[1] - config_.standoff * push_dir_[1]);
      r[2] = e[2] - o[2];
      return 3;
    case ManipulationResidual::kEffectorPosition:
      for (int i = 0; i < 3; ++i) r[i] = e[i] - target[i];
      return 3;
    case ManipulationResidual::kPosture:
      for (int i = 0; i < robot_.joints(); ++i) r[i] = d->qpos[robot_.joint_qpos[i]] - home_[i];
      return robot_.joints();
    case ManipulationResidual::kJointVelocity:
      for (int i = 0; i < robot_.joints(); ++i) r[i] = d->qvel[robot_.joint_dof[i]];
      return robot_.joints();
    case ManipulationResidual::kEffort:
      for (int i = 0; i < robot_.joints(); ++i) r[i] = d->actuator_force[i] * gear_[i];
      return robot_.joints();
  }
  return 0;
}

double ManipulationTask::StageCost(const mjModel*, const mjData* d, int) const {
  double r[kMaxJoints];
  double cost = 0;
  for (const ManipulationCostTerm& t : config_.costs) {
    const int n = Residual(t.residual, d, t.target.data(), r);
    cost += t.weight * ApplyNorm(t.norm, r, t.scale.empty() ? nullptr : t.scale.data(), n, t.delta);
  }
  return cost;
}

}  // namespace wbmppi
