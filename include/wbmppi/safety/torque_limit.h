#pragma once
/// @file
/// Safety check: PD commands limited in joint torque and mechanical power.

#include <mujoco/mujoco.h>

#include <array>
#include <vector>

#include "wbmppi/safety/pd_command.h"

namespace wbmppi {

/// For the measured q, qd, limits |tau_j| to tau_max_j and, where the torque delivers power
/// (tau_j qd_j > 0), to power_max / |qd_j| (power_max <= 0: no power limit; braking torques are
/// never power-limited, so damping stays damping) by moving q_des_j (kp > 0) or, with kp = 0,
/// tau_ff_j, so that the command's torque at (q, qd) equals the limit exactly. The motor-side PD
/// runs faster than the commands, so this bounds the torque at the state the command was computed
/// for. Allocation-free.
class TorqueLimit {
 public:
  /// One limit per joint (1 .. kMaxJoints, actuator order). Throws ConfigError for a
  /// non-positive torque limit or a bad count.
  TorqueLimit(const std::vector<double>& tau_max, double power_max_w);
  /// Joint torque limits from the model's actuator force ranges times their gears, scaled by
  /// `fraction` (0, 1].
  static TorqueLimit FromModel(const mjModel* m, double fraction, double power_max_w);

  /// Limits in place; returns the number of joints limited.
  int Apply(PdCommand* command, const double* q, const double* qd) const;

  /// The bound [N m] on |tau| for a torque tau [N m] at joint velocity qd [rad/s].
  double Bound(int j, double tau, double qd) const;

 private:
  int joints_ = 0;
  std::array<double, kMaxJoints> tau_max_{};
  double power_max_ = 0;
};

}  // namespace wbmppi
