#include "wbmppi/task/box_terms.h"

#include <cmath>

#include "wbmppi/config/config_error.h"
#include "wbmppi/robot/robot_description.h"

namespace wbmppi {

BoxTerms::BoxTerms(const mjModel* m, const std::string& body, const std::array<double, 2>& target,
                   double deceleration)
    : target_(target), rest_factor_(deceleration > 0 ? 0.5 / deceleration : 0.0) {
  const int box = mj_name2id(m, mjOBJ_BODY, body.c_str());
  // A free box, or a planar one whose first two qpos are its world x and y as a free joint's are.
  if (box < 0 || WorldPositionCoords(m, box) < 2)
    throw ConfigError("walk task: the box cost or a box phase needs a free body '" + body +
                      "' (or a planar one: slides along x and y first, at the world's origin) in "
                      "the planner model (field 'task.box_body')");
  qpos_ = m->jnt_qposadr[m->body_jntadr[box]];
  dof_ = m->jnt_dofadr[m->body_jntadr[box]];
}

double BoxTerms::PushYaw(const double* qpos) const {
  const double* box = Pose(qpos);
  return std::atan2(target_[1] - box[1], target_[0] - box[0]);
}

int BoxTerms::Residual(WalkResidual kind, const mjData* d, const double* p, double* r) const {
  const double* b = Pose(d->qpos);
  switch (kind) {
    case WalkResidual::kBoxPosition:
      r[0] = weight_ * (b[0] - target_[0]);
      r[1] = weight_ * (b[1] - target_[1]);
      return 2;
    case WalkResidual::kBoxRestPosition: {
      const double vx = d->qvel[dof_], vy = d->qvel[dof_ + 1];
      const double k = rest_factor_ * std::hypot(vx, vy);  // stopping distance / speed
      r[0] = weight_ * (b[0] + k * vx - target_[0]);
      r[1] = weight_ * (b[1] + k * vy - target_[1]);
      return 2;
    }
    case WalkResidual::kBoxVelocity: {
      const double ux = target_[0] - b[0], uy = target_[1] - b[1];
      const double n = std::hypot(ux, uy);
      const double s = n > 1e-9 ? speed_ / n : 0.0;
      r[0] = weight_ * (d->qvel[dof_] - s * ux);
      r[1] = weight_ * (d->qvel[dof_ + 1] - s * uy);
      return 2;
    }
    case WalkResidual::kPushAlignment: {
      const double ux = target_[0] - b[0], uy = target_[1] - b[1];
      const double n = std::hypot(ux, uy);
      r[0] = n > 1e-9 ? weight_ * (ux * (p[1] - b[1]) - uy * (p[0] - b[0])) / n : 0.0;
      return 1;
    }
    default:
      return 0;
  }
}

}  // namespace wbmppi
