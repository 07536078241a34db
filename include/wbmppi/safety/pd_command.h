#pragma once
/// @file
/// Joint PD targets for a robot's actuated joints, the unit the safety layer checks and the robot
/// applies.

#include <array>

#include "wbmppi/robot/robot_description.h"

namespace wbmppi {

/// tau_j = kp_j (q_des_j - q_j) + kd_j (qd_des_j - qd_j) + tau_ff_j, joints in actuator order.
/// Units: rad, rad/s, N m/rad, N m s/rad, N m. Fixed capacity (no allocation); the entries past
/// the robot's joint count are unused and stay 0.
struct PdCommand {
  std::array<double, kMaxJoints> q_des{}, qd_des{}, kp{}, kd{}, tau_ff{};

  /// The joint torque this command produces at joint angle q and velocity qd [N m].
  double Torque(int j, double q, double qd) const {
    return kp[j] * (q_des[j] - q) + kd[j] * (qd_des[j] - qd) + tau_ff[j];
  }
  /// True if every kp is 0 and every feed-forward term is 0 (a damping or limp command).
  bool IsDamping() const;
};

/// Damping mode: kp 0, kd `kd` on every joint, no targets, no feed-forward.
PdCommand DampingCommand(double kd);

}  // namespace wbmppi
