#pragma once
/// @file
/// The walk family's root terms: the root's position against the goal, its attitude against a
/// reference (yaw toward the goal or along a push, pitch toward the goal or along the terrain),
/// the commanded forward speed and the remaining body velocities.

#include <mujoco/mujoco.h>

#include <array>
#include <utility>
#include <vector>

#include "wbmppi/task/walk_residual.h"

namespace wbmppi {

/// Evaluates the body term set's residuals (TermSetOf(r) == TermSet::kBody) for one iteration's
/// references. Prepare() on the planning thread, Residual() from any worker.
class BodyTerms {
 public:
  /// @param root_qpos, root_dof addresses of the root's free joint in qpos and qvel.
  /// @param face_goal_distance yaw faces the goal while farther than this [m], else holds.
  /// @param max_pitch |pitch reference| limit [rad].
  /// @param root_body the robot's root body (its subtree's centre of mass).
  /// @param feet foot geoms (com_over_feet).
  /// @param model if given, the robot's body masses are read for com_velocity and capture_point
  /// (the velocity is 0 without), and gravity for capture_point.
  BodyTerms(int root_qpos, int root_dof, double face_goal_distance, double max_pitch, int root_body,
            std::vector<int> feet, const mjModel* model = nullptr);

  /// Prepares one iteration from the start state's qpos.
  /// @param goal root goal (world) [m]; @param speed commanded forward speed [m/s].
  /// @param fixed_yaw if not null, the yaw to face [rad] (pushing, or a phase's heading); else
  /// the goal's direction.
  /// @param terrain_pitch if not null, the pitch reference [rad]; else minus the goal's elevation.
  /// @param face_goal false: hold the yaw (and no goal pitch) however far the goal is.
  /// @param side commanded speed to the root's left [m/s] (task.step_toward_goal), 0 otherwise.
  void Prepare(const double* qpos, const std::array<double, 3>& goal, double speed,
               const double* fixed_yaw, const double* terrain_pitch, bool face_goal = true,
               double side = 0);

  /// Writes residual `kind` of state d into r; returns its size.
  int Residual(WalkResidual kind, const mjData* d, double* r) const;

  /// The heading of the orientation reference of the last Prepare() [rad].
  double yaw_reference() const { return yaw_ref_; }
  /// Orientation reference (w, x, y, z) of the last Prepare().
  const std::array<double, 4>& attitude_reference() const { return quat_ref_; }
  /// Measured root pitch [rad] (ZYX Euler, positive = nose down) of root quaternion q (w,x,y,z).
  static double Pitch(const double* q);
  /// Heading [rad] (ZYX Euler yaw) of root quaternion q (w, x, y, z).
  static double Yaw(const double* q);
  /// A world-frame velocity `v_world` in the frame of a root with quaternion `quat` (w,x,y,z).
  static void BodyLinearVelocity(const double* quat, const double* v_world, double* v_body);

 private:
  /// The robot's centre-of-mass velocity (world) [m/s] from the last velocity pass.
  void ComVelocity(const mjData* d, double* v_com) const;
  /// The mean position (world) of the foot geoms [m] from the last position pass.
  void FeetCentroid(const mjData* d, double* c) const;

  int root_qpos_, root_dof_;
  double face_goal_distance_, max_pitch_;
  int root_body_;
  std::vector<int> feet_;
  std::vector<double>
      mass_;  // robot bodies root_body_, root_body_ + 1, ... (a subtree is contiguous)
  double total_mass_ = 0;
  double gravity_ = 9.81;  ///< |g| of the model [m/s^2]
  std::array<double, 3> goal_{};
  std::array<double, 4> quat_ref_{1, 0, 0, 0};
  double speed_ = 0;
  double side_ = 0;  // commanded speed to the root's left [m/s]
  double yaw_ref_ = 0;
  bool have_yaw_ = false;
};

}  // namespace wbmppi
