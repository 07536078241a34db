#pragma once
/// @file
/// Safety check: joint targets clamped inside the joint limits, less a margin.

#include <mujoco/mujoco.h>

#include <array>

#include "wbmppi/safety/pd_command.h"

namespace wbmppi {

/// Clamps q_des_j into [lower_j + margin, upper_j - margin] (the Unitree SDK's PositionProtect
/// uses 0.087 rad). Allocation-free.
class JointLimitClamp {
 public:
  /// Throws std::invalid_argument if the margin leaves an empty range for some joint.
  JointLimitClamp(const std::array<double, 12>& lower, const std::array<double, 12>& upper,
                  double margin_rad);
  /// The limits of the joints the model's 12 actuators drive (all must be limited).
  static JointLimitClamp FromModel(const mjModel* m, double margin_rad);

  /// Clamps in place; returns the number of joints clamped.
  int Apply(PdCommand* command) const;

  double lower(int j) const { return lo_[j]; }
  double upper(int j) const { return hi_[j]; }

 private:
  std::array<double, 12> lo_{}, hi_{};
};

}  // namespace wbmppi
