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

ManipulationTermFields ManipulationTermFieldsOf(ManipulationResidual r) {
  ManipulationTermFields f;
  switch (r) {
    case ManipulationResidual::kObjectPosition:
    case ManipulationResidual::kPushPoint:
      f.body = true, f.target_min = 0, f.target_max = 2;
      break;
    case ManipulationResidual::kObjectVelocity:
      f.body = true;
      break;
    case ManipulationResidual::kObjectOrientation:
      f.body = true, f.target_min = f.target_max = 4;
      break;
    case ManipulationResidual::kEffectorPosition:
      f.site = true, f.target_min = f.target_max = 3;
      break;
    default:
      break;
  }
  return f;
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
    TermState state;
    state.qpos = object_qpos_;
    state.dof = object_dof_;
    state.target = {config.target[0], config.target[1]};
    if (!t.body.empty()) {  // an object of its own
      const int b = mj_name2id(m, mjOBJ_BODY, t.body.c_str());
      if (b < 0 || WorldPositionCoords(m, b) != 3)
        throw ConfigError(field + "body': '" + t.body +
                          "' is not a free body of the planner model (bodies: " +
                          ModelNames(m, mjOBJ_BODY, m->nbody) + ")");
      state.qpos = m->jnt_qposadr[m->body_jntadr[b]];
      state.dof = m->jnt_dofadr[m->body_jntadr[b]];
      if (t.target.empty() && t.residual != ManipulationResidual::kObjectVelocity)
        throw ConfigError(field + "target': is required with a body of the term's own");
    }
    if (UsesObject(t.residual) && state.qpos < 0)
      throw ConfigError(
          field + "residual': needs an object (task.manipulation.object, or the term's body)");
    if (t.target.size() == 2) state.target = {t.target[0], t.target[1]};
    if (!t.site.empty()) {
      state.frame = mj_name2id(m, mjOBJ_SITE, t.site.c_str());
      if (state.frame < 0)
        throw ConfigError(field + "site': the model has no site '" + t.site +
                          "' (sites: " + ModelNames(m, mjOBJ_SITE, m->nsite) + ")");
    }
    const int n = ManipulationResidualSize(t.residual, robot_.joints());
    if (!t.scale.empty() && static_cast<int>(t.scale.size()) != n)
      throw ConfigError(field + "scale': has " + std::to_string(t.scale.size()) +
                        " entries; allowed 0 or " + std::to_string(n));
    if (t.residual == ManipulationResidual::kObjectOrientation) mju_normalize4(t.target.data());
    terms_.push_back(state);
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
  return CostTermNames(config_.costs, ManipulationResidualNames());
}

bool ManipulationTask::SetCostWeight(int term, double weight) {
  return SetCostTermWeight(config_.costs, term, weight);
}

ScoringTargets ManipulationTask::scoring() const {
  ScoringTargets s;
  s.final_goal = {config_.target[0], config_.target[1]};
  s.box_target = s.final_goal;
  s.phases = 1;
  return s;
}

void ManipulationTask::BeginIteration(const mjModel*, const mjData* start, double, int, double) {
  for (TermState& t : terms_) {
    if (t.qpos < 0) continue;
    const double* o = start->qpos + t.qpos;
    const double dx = t.target[0] - o[0], dy = t.target[1] - o[1];
    const double n = std::hypot(dx, dy);
    if (n > 1e-6) t.push_dir = {dx / n, dy / n};  // at the target: keep the last direction
  }
}

int ManipulationTask::Residual(int term, const mjData* d, double* r) const {
  const ManipulationCostTerm& c = config_.costs[term];
  const TermState& t = terms_[term];
  const double* o = t.qpos >= 0 ? d->qpos + t.qpos : nullptr;
  const double* e = d->site_xpos + 3 * effector_;
  switch (c.residual) {
    case ManipulationResidual::kObjectPosition:
      r[0] = o[0] - t.target[0];
      r[1] = o[1] - t.target[1];
      return 2;
    case ManipulationResidual::kObjectVelocity:
      r[0] = d->qvel[t.dof];
      r[1] = d->qvel[t.dof + 1];
      return 2;
    case ManipulationResidual::kObjectOrientation:
      mju_subQuat(r, o + 3, c.target.data());
      return 3;
    case ManipulationResidual::kPushPoint:
      r[0] = e[0] - (o[0] - config_.standoff * t.push_dir[0]);
      r[1] = e[1] - (o[1] - config_.standoff * t.push_dir[1]);
      r[2] = e[2] - o[2];
      return 3;
    case ManipulationResidual::kEffectorPosition: {
      double p[3];
      if (t.frame >= 0) {  // the target in the site's frame
        mju_mulMatVec(p, d->site_xmat + 9 * t.frame, c.target.data(), 3, 3);
        mju_addTo3(p, d->site_xpos + 3 * t.frame);
      } else {
        mju_copy3(p, c.target.data());
      }
      for (int i = 0; i < 3; ++i) r[i] = e[i] - p[i];
      return 3;
    }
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
  for (std::size_t i = 0; i < config_.costs.size(); ++i) {
    const ManipulationCostTerm& t = config_.costs[i];
    const int n = Residual(static_cast<int>(i), d, r);
    cost += t.weight * ApplyNorm(t.norm, r, t.scale.empty() ? nullptr : t.scale.data(), n, t.delta);
  }
  return cost;
}

}  // namespace wbmppi
