#pragma once
/// @file
/// The walk family's leg terms: joint angles and joint targets against the gait's reference over
/// the horizon, joint velocities and accelerations, the joints' effort, and swing-foot clearance.

#include <mujoco/mujoco.h>

#include <array>
#include <string>
#include <vector>

#include "wbmppi/robot/robot_description.h"
#include "wbmppi/task/gait.h"
#include "wbmppi/task/walk_residual.h"

namespace wbmppi {

/// The gait against the model. The standing pose is every actuated joint's angle in keyframe
/// `keyframe` (trot legs' angles replaced by gait.home when it is set). The robot can trot when
/// every leg has three actuated joints whose thigh and knee hinges lie along the root's y axis.
/// Then each leg gets its own lengths (gait.thigh_length / calf_length, else the knee body's
/// offset from the thigh body and the foot geom's from the knee body), axis signs, knee direction
/// (the sign of its knee angle in the keyframe; backwards without one), stance height (gait field,
/// else LegFk of its standing angles) and phase offset. Throws ConfigError naming the field to
/// set when the model cannot answer.
GaitModel ResolveGait(const GaitConfig& gait, const mjModel* model, const RobotDescription& robot,
                      const std::string& keyframe);

/// Evaluates the leg term set's residuals (TermSetOf(r) == TermSet::kLegs). Prepare() on the
/// planning thread, Residual() from any worker.
class LegTerms {
 public:
  /// @param robot joints in actuator order with their servo gains or motor torque constants.
  /// @param gait the config's gait; resolved here against `model` and `keyframe` (ResolveGait).
  /// @param max_horizon the longest horizon Prepare() will be asked for.
  LegTerms(const mjModel* model, const RobotDescription& robot, const GaitConfig& gait,
           const std::string& keyframe, int max_horizon);

  /// Joint-target reference at time t [s]: the trot at forward speed v [m/s] with per-leg stance
  /// depth offsets [m], the root's measured pitch [rad], the lateral stepping speed [m/s]
  /// (gait.lateral_feedback) and the yaw rate [rad/s] (gait.turn_gain), or the standing pose.
  JointTargets Reference(bool trot, double t, double v, const double* depth_offsets,
                         double root_pitch, double lateral = 0, double yaw_rate = 0) const;

  /// Fills the reference of steps 0..horizon (step k at t0 + k dt).
  void Prepare(bool trot, double t0, int horizon, double dt, double speed,
               const double* depth_offsets, double root_pitch, double lateral = 0,
               double yaw_rate = 0);

  /// Writes residual `kind` of state d at rollout step `step` into r; returns its size.
  int Residual(WalkResidual kind, const mjData* d, int step, double* r) const;

  const TrotGait& gait() const { return gait_; }

  /// True if every actuator is a position servo, so that the reference is in control units.
  bool controls_are_targets() const;
  /// Number of joints (one per actuator, in actuator order).
  int joints() const { return joints_; }
  /// The joint-target reference of step k (0..horizon) of the last Prepare().
  const JointTargets& reference(int step) const { return uref_[step]; }

 private:
  TrotGait gait_;
  int joints_ = 0;
  std::array<int, kMaxJoints> joint_qpos_{};
  std::array<int, kMaxJoints> joint_dof_{};
  std::array<double, kMaxJoints> kp_{};
  std::array<double, kMaxJoints> kd_{};
  std::array<bool, kMaxJoints> servo_{};
  std::array<double, kMaxJoints> torque_per_ctrl_{};
  int feet_ = 0;
  std::array<int, kMaxFeet> foot_geom_{};
  std::array<double, kMaxFeet> foot_rest_{};  // foot geom height in the keyframe [m]
  // Per step: each foot's swing lift target [m], NaN in stance (foot_clearance).
  std::vector<std::array<double, kMaxFeet>> lift_;
  std::vector<JointTargets> uref_;  // horizon + 1 entries
  JointTargets stand_{};            // the standing pose (posture residual)
};

}  // namespace wbmppi
