#pragma once
/// @file
/// Where the legged robot's state lives in a model: trunk free joint, 12 leg joints, feet, optional
/// box.

#include <mujoco/mujoco.h>

#include <array>
#include <string>

namespace wbmppi {

/// Addresses looked up once by name: body "trunk" (free joint), the 12 joint actuators in actuator
/// order, geoms "FR_foot", "FL_foot", "RR_foot", "RL_foot", and a free body "box" if present.
struct RobotLayout {
  int root_qpos = 0, root_dof = 0;
  std::array<int, 12> joint_qpos{}, joint_dof{};
  std::array<int, 4> foot_geom{};
  int box_qpos = -1, box_dof = -1;  ///< -1 without a free "box" body

  /// Throws ConfigError "<who>: ..." naming what the model lacks.
  static RobotLayout Find(const mjModel* m, const std::string& who);
};

}  // namespace wbmppi
