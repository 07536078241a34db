#pragma once
/// @file
/// Safety check: joint targets clamped inside the joint limits, less a margin.

#include <mujoco/mujoco.h>

#include <array>
#include <vector>

#include "wbmppi/safety/pd_command.h"

namespace wbmppi {

/// Clamps q_des_j into [lower_j + margin, upper_j - margin] (the Unitree SDK's PositionProtect
/// uses 0.087 rad). Allocation-free.
class JointLimitClamp {
 public:
  /// One entry per joint (1 .. kMaxJoints, actuator order). Throws ConfigError if the sizes differ
  /// or the margin leaves an empty range for some joint.
  JointLimitClamp(const std::vector<double>& lower, const std::vector<double>& upper,
                  double margin_rad);
  /// The limits of the joints the model's actuators drive (all must be limited).
  static JointLimitClamp FromModel(const mjModel* m, double margin_rad);

  /// Clamps in place; returns the number of joints clamped.
  int Apply(PdCommand* command) const;

  double lower(int j) const { return lo_[j]; }
  double upper(int j) const { return hi_[j]; }

 private:
  int joints_ = 0;
  std::array<double, kMaxJoints> lo_{}, hi_{};
};

}  // namespace wbmppi
