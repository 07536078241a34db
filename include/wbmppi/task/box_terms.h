#pragma once
/// @file
/// The walk family's box terms: the box's horizontal distance to its target, that of the point
/// where it would come to rest, its horizontal velocity, and the root's offset from the line along
/// which it pushes the box there.

#include <mujoco/mujoco.h>

#include <array>
#include <string>

#include "wbmppi/task/walk_residual.h"

namespace wbmppi {

/// Evaluates the box term set's residuals (TermSetOf(r) == TermSet::kBox) for a free body, or a
/// planar one (scene.h's BoxKind::kPlanar).
class BoxTerms {
 public:
  /// Throws ConfigError if `body` is neither a free nor a planar body of the planner model.
  /// `deceleration` [m/s^2] is the box's own while free (the rest-position term; 0 = not used).
  BoxTerms(const mjModel* model, const std::string& body, const std::array<double, 2>& target,
           double deceleration = 0.0);

  /// The box's qpos within a qpos vector of the planner model: its world x and y first (then, for
  /// a free box, z and the quaternion; for a planar box, its yaw).
  const double* Pose(const double* qpos) const { return qpos + qpos_; }
  /// Yaw [rad] of the push direction box -> target for the box in qpos.
  double PushYaw(const double* qpos) const;

  /// Scales the residuals by the current phase's box weight; `speed` [m/s] is the velocity
  /// residual's reference along the push direction (the commanded speed).
  void Prepare(double weight, double speed) {
    weight_ = weight;
    speed_ = speed;
  }
  /// Writes residual `kind` of state d into r; `root` is the root's position [m]. Returns its
  /// size.
  int Residual(WalkResidual kind, const mjData* d, const double* root, double* r) const;

  const std::array<double, 2>& target() const { return target_; }

 private:
  int qpos_ = -1;
  int dof_ = -1;  // its x, y velocity (free: world linear velocity; planar: the slides)
  std::array<double, 2> target_;
  double rest_factor_ = 0;  // 1 / (2 deceleration), 0 without one
  double weight_ = 1;
  double speed_ = 0;
};

}  // namespace wbmppi
