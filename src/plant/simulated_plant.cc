#include "wbmppi/plant/simulated_plant.h"

#include <algorithm>
#include <cmath>

#include "wbmppi/config/config_error.h"
#include "wbmppi/plant/scene.h"

namespace wbmppi {

ModelPtr LoadPlantModel(const PlantSetup& config) {
  ModelPtr m =
      LoadScene(config.model.plant, "plant", config.scene, KeyframeXml(config.model.keyframes));
  ApplySolver(m.get(), config.model.plant_solver);
  ApplyMotorPd(m.get(), config.robot.motor_pd);
  return m;
}

SimulatedPlant::SimulatedPlant(const PlantSetup& config)
    : push_(config.push),
      hold_dt_(config.plant.control_timing == ControlTiming::kRolloutHold ? config.planner_dt
                                                                          : 0.0) {
  model_ = LoadPlantModel(config);
  const int key =
      KeyframeId(model_.get(), config.model.keyframe, "plant '" + config.model.plant + "'");
  // The scored object: the task's free body (the scene's box by default, see scene.h).
  try {
    robot_ = RobotDescription::FromModel(model_.get(), config.robot, "plant", config.object);
  } catch (const ConfigError& e) {  // name the model file the names were looked up in
    throw ConfigError("model '" + config.model.plant + "': " + e.what());
  }
  ApplyPerturbation(model_.get(), robot_.root_body, config.plant.perturb, "plant");
  for (int i = 0; i < model_->nu; ++i)
    joint_damping_.push_back(
        model_->dof_damping[model_->jnt_dofadr[model_->actuator_trnid[2 * i]]]);
  data_ = DataPtr(mj_makeData(model_.get()));
  mj_resetDataKeyframe(model_.get(), data_.get(), key);
  mj_forward(model_.get(), data_.get());
  delay_steps_ =
      DelaySteps(config.plant.perturb.actuation_delay_s, timestep(), "actuation_delay_s");
  state_delay_steps_ = DelaySteps(config.plant.perturb.state_delay_s, timestep(), "state_delay_s");
  if (delay_steps_ > 0) {
    const int nu = model_->nu;
    ring_.resize(static_cast<std::size_t>(delay_steps_) * nu);
    for (int k = 0; k < delay_steps_; ++k)
      std::copy(data_->ctrl, data_->ctrl + nu, ring_.begin() + k * nu);
    command_.resize(nu);
  }
  if (config.plant.engine == PlantEngine::kOde)
    ode_ = std::make_unique<OdeWorld>(model_.get(), data_.get(), config.plant.ode);
  if (push_.enabled) {
    push_body_ = push_.body.empty() ? robot_.root_body
                                    : mj_name2id(model_.get(), mjOBJ_BODY, push_.body.c_str());
    if (push_body_ < 0)
      throw ConfigError("field 'run.push.body': plant model has no body '" + push_.body + "'");
  }
}

SimulatedPlant::~SimulatedPlant() = default;

void SimulatedPlant::Step(const Plan& plan, double lead_s) {
  double t = data_->time + lead_s;
  if (hold_dt_ > 0) {  // the start of the planner step this time falls in (rollout convention)
    const double k = std::floor((t - plan.start_time()) / hold_dt_ + kKnotTimeTolerance / hold_dt_);
    t = plan.start_time() + std::max(0.0, k) * hold_dt_;
  }
  plan.Evaluate(t, data_->ctrl);
  Delay();
  Advance();
}

void SimulatedPlant::Delay() {
  if (delay_steps_ == 0) return;
  const int nu = model_->nu;
  double* slot = ring_.data() + ring_pos_ * nu;
  std::copy(data_->ctrl, data_->ctrl + nu, command_.begin());
  std::copy(slot, slot + nu, data_->ctrl);
  std::copy(command_.begin(), command_.end(), slot);
  ring_pos_ = (ring_pos_ + 1) % delay_steps_;
}

void SimulatedPlant::StepPd(const PdCommand& c) {
  mjModel* m = model_.get();
  mjData* d = data_.get();
  for (int i = 0; i < m->nu; ++i) {
    const int dof = m->jnt_dofadr[m->actuator_trnid[2 * i]];
    // The actuator's force f = gain u + b1 (g q) + b2 (g qdot) acts on the joint as g f: gain kp/g
    // and b1 -kp/g^2 give g f = kp (u - q). The joint keeps its own damping; b2 adds the rest of
    // kd, so the model's own gains (RobotDescription's kp, kd) give exactly the model's servo
    // (robot.motor_pd's torque motors have g != 1; the Go1's position servos g = 1).
    const double g = m->actuator_gear[6 * i];
    m->actuator_gainprm[mjNGAIN * i] = c.kp[i] / g;
    m->actuator_biasprm[mjNBIAS * i + 1] = -c.kp[i] / (g * g);
    m->actuator_biasprm[mjNBIAS * i + 2] = -(c.kd[i] - joint_damping_[i]) / (g * g);
    d->ctrl[i] = c.q_des[i];
    d->qfrc_applied[dof] = c.kd[i] * c.qd_des[i] + c.tau_ff[i];
  }
  Delay();  // the position targets; gains and feed-forward act at once
  Advance();
}

double SimulatedPlant::JointTorque(int i) const {
  const int dof = model_->jnt_dofadr[model_->actuator_trnid[2 * i]];
  return model_->actuator_gear[6 * i] * data_->actuator_force[i] + data_->qfrc_passive[dof] +
         data_->qfrc_applied[dof];
}

void SimulatedPlant::Advance() {
  mjData* d = data_.get();
  if (push_body_ >= 0) {
    const bool on = d->time >= push_.start_s && d->time < push_.start_s + push_.duration_s;
    double* f = d->xfrc_applied + 6 * push_body_;
    for (int i = 0; i < 3; ++i) f[i] = on ? push_.force[i] : 0.0;
  }
  if (ode_)
    ode_->Step(model_.get(), d);
  else
    mj_step(model_.get(), d);
  CountWarnings();
}

void SimulatedPlant::CountWarnings() {
  mjData* d = data_.get();
  for (int i = 0; i < mjNWARNING; ++i) {
    if (d->warning[i].number == 0) continue;
    if (first_warning_.empty()) first_warning_ = mju_warningText(i, d->warning[i].lastinfo);
    warnings_ += d->warning[i].number;
    d->warning[i].number = 0;  // counted: the next step reports only new ones
  }
}

}  // namespace wbmppi
