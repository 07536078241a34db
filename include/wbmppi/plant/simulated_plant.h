#pragma once
/// @file
/// The simulated robot: the plant model stepped with a plan's joint targets, plus perturbations.

#include <memory>
#include <string>
#include <vector>

#include "wbmppi/planner/plan.h"
#include "wbmppi/plant/mujoco_model.h"
#include "wbmppi/plant/ode_world.h"
#include "wbmppi/plant/plant_config.h"
#include "wbmppi/robot/robot_description.h"
#include "wbmppi/robot/robot_state_view.h"
#include "wbmppi/safety/pd_command.h"

namespace wbmppi {

/// The plant's model as SimulatedPlant loads it, before plant.perturb: the scene, the plant's
/// physics overrides and robot.motor_pd (the model an identifier predicts the robot with).
ModelPtr LoadPlantModel(const PlantSetup& config);

/// Owns the plant model and data (MuJoCo, plant variant: dt 0.002 s, elliptic cone). Each Step()
/// applies the plan evaluated at the plant's time as joint targets, the configured push when
/// active, and advances one plant timestep, with MuJoCo or, with plant.engine: ode, with ODE
/// (OdeWorld), whose state is mirrored into data() so every reader sees the same layout.
/// plant.perturb changes the plant model (payload, gains, friction, ...: ApplyPerturbation) and
/// delays the actuators' commands (actuation_delay_s); its state_delay_s is the loops' business.
class SimulatedPlant {
 public:
  /// Loads config.model.plant, resets to config.model.keyframe (PlantSetupOf(run config) gives
  /// the sections). Throws ConfigError.
  explicit SimulatedPlant(const PlantSetup& config);
  ~SimulatedPlant();

  /// One plant step with the plan's controls (plant.control_timing: at the plant's time, or held
  /// per planner step as the rollouts saw them). `lead_s` > 0 sends the command the plan gives
  /// for lead_s later (delay compensation of a known actuation delay).
  void Step(const Plan& plan, double lead_s = 0);
  /// One plant step with PD targets and their own gains, as the robot's motor drivers apply them:
  /// actuator j's stiffness becomes kp_j (its force range still clips that part), joint damping
  /// kd_j (integrated implicitly, like the model's own damping), and kd_j qd_des_j + tau_ff_j is
  /// applied as a joint force. Requires position-servo actuators on every actuated joint.
  void StepPd(const PdCommand& command);
  /// Joint torque [N m] of actuator i in the last step (forces are computed at the step's start
  /// state): actuator force plus the joint's passive (damping) and applied forces.
  double JointTorque(int i) const;
  /// The ctrl the actuators apply in the next step [nu]: with an actuation delay of n steps the
  /// command given n steps earlier (the keyframe's ctrl before then), else data()->ctrl.
  const double* next_applied_ctrl() const {
    return delay_steps_ > 0 ? ring_.data() + ring_pos_ * model_->nu : data_->ctrl;
  }
  /// The command sent for the last step (nu), before any actuation delay.
  const double* sent_ctrl() const { return delay_steps_ > 0 ? command_.data() : data_->ctrl; }
  /// Actuation delay in plant steps (plant.perturb.actuation_delay_s / timestep).
  int actuation_delay_steps() const { return delay_steps_; }
  /// plant.perturb.state_delay_s in plant steps (the loops feed the planner that late).
  int state_delay_steps() const { return state_delay_steps_; }

  const mjModel* model() const { return model_.get(); }
  const mjData* data() const { return data_.get(); }
  double time() const { return data_->time; }
  double timestep() const { return model_->opt.timestep; }
  /// The plant's state as the monitor and the loop core read it (valid while the plant lives).
  RobotStateView state() const {
    return RobotStateView(model_.get(), data_.get(), robot_, &warnings_, &first_warning_);
  }
  /// Root position (x, y, z) [m] in the world (a fixed base: its body's, from the last position
  /// pass).
  const double* root_position() const { return state().root_position(); }
  double root_height() const { return state().root_height(); }
  /// MuJoCo warnings raised by plant steps so far (bad accelerations, contact buffer full, ...),
  /// counted from mjData::warning, and the text of the first one ("" if none).
  long warnings() const { return warnings_; }
  const std::string& first_warning() const { return first_warning_; }
  /// The robot's description in the plant model.
  const RobotDescription& robot() const { return robot_; }
  /// Box position (x, y, z) [m], or nullptr if the plant's scene has no free box.
  const double* box_position() const { return state().box_position(); }
  /// World z component of the root's z axis (1 = upright).
  double root_upright() const { return state().root_upright(); }

 private:
  void Delay();    // the command in data_->ctrl goes into the ring; the delayed one comes out
  void Advance();  // push, then mj_step
  ModelPtr model_;
  DataPtr data_;
  std::unique_ptr<OdeWorld> ode_;  // plant.engine: ode
  PushConfig push_;
  double hold_dt_ = 0;  // plant.control_timing: rollout_hold: the planner dt, else 0
  RobotDescription robot_;
  long warnings_ = 0;
  std::string first_warning_;
  void CountWarnings();
  int push_body_ = -1;
  int delay_steps_ = 0;
  int state_delay_steps_ = 0;
  std::vector<double> ring_;  // delay_steps_ x nu commands, oldest at ring_pos_
  std::vector<double> command_;
  int ring_pos_ = 0;
  std::vector<double> joint_damping_;  // each actuator's joint's own damping (StepPd)
};

}  // namespace wbmppi
