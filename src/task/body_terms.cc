#include "wbmppi/task/body_terms.h"

#include <algorithm>
#include <cmath>

namespace wbmppi {

BodyTerms::BodyTerms(int root_qpos, int root_dof, double face_goal_distance, double max_pitch,
                     int root_body, std::vector<int> feet, const mjModel* m)
    : root_qpos_(root_qpos),
      root_dof_(root_dof),
      face_goal_distance_(face_goal_distance),
      max_pitch_(max_pitch),
      root_body_(root_body),
      feet_(std::move(feet)) {
  if (!m) return;
  gravity_ = mju_norm3(m->opt.gravity);
  for (int b = root_body; b < m->nbody; ++b) {
    int a = b;
    while (a > root_body) a = m->body_parentid[a];
    if (a != root_body) break;  // past the root's subtree
    mass_.push_back(m->body_mass[b]);
    total_mass_ += m->body_mass[b];
  }
}

double BodyTerms::Pitch(const double* q) {
  return std::asin(std::clamp(2 * (q[0] * q[2] - q[3] * q[1]), -1.0, 1.0));
}

double BodyTerms::Yaw(const double* q) {
  return std::atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3]));
}

void BodyTerms::Prepare(const double* qpos, const std::array<double, 3>& goal, double speed,
                        const double* fixed_yaw, const double* terrain_pitch, bool face_goal,
                        double side) {
  goal_ = goal;
  speed_ = speed;
  side_ = side;
  const double* p = qpos + root_qpos_;
  const double* q = p + 3;
  const double dx = goal_[0] - p[0];
  const double dy = goal_[1] - p[1];
  const double dxy = std::hypot(dx, dy);
  double pitch = 0;
  if (!have_yaw_) {
    yaw_ref_ = Yaw(q);
    have_yaw_ = true;
  }
  if (fixed_yaw) {
    yaw_ref_ = *fixed_yaw;
  } else if (face_goal && dxy > face_goal_distance_) {
    yaw_ref_ = std::atan2(dy, dx);
    pitch = -std::atan2(goal_[2] - p[2], dxy);
  }
  if (terrain_pitch) pitch = *terrain_pitch;
  pitch = std::clamp(pitch, -max_pitch_, max_pitch_);
  // q_ref = yaw about z, then pitch about the new y (ZY Euler).
  const double cy = std::cos(0.5 * yaw_ref_), sy = std::sin(0.5 * yaw_ref_);
  const double cp = std::cos(0.5 * pitch), sp = std::sin(0.5 * pitch);
  quat_ref_ = {cy * cp, -sy * sp, cy * sp, sy * cp};
}

void BodyTerms::BodyLinearVelocity(const double* quat, const double* v_world, double* v_body) {
  double inverse[4] = {quat[0], quat[1], quat[2], quat[3]};
  mju_negQuat(inverse, inverse);
  mju_rotVecQuat(v_body, v_world, inverse);
}

void BodyTerms::FeetCentroid(const mjData* d, double* c) const {
  c[0] = c[1] = c[2] = 0;
  for (int g : feet_)
    for (int k = 0; k < 3; ++k) c[k] += d->geom_xpos[3 * g + k];
  const double n = static_cast<double>(feet_.size());
  for (int k = 0; k < 3; ++k) c[k] /= n;
}

void BodyTerms::ComVelocity(const mjData* d, double* v_com) const {
  // Each body's linear velocity at its centre of mass from MuJoCo's com-based cvel (angular,
  // linear, taken at the subtree centre of mass of the body's tree root), mass-weighted.
  v_com[0] = v_com[1] = v_com[2] = 0;
  if (total_mass_ <= 0) return;
  const double* c = d->subtree_com + 3 * root_body_;
  for (size_t i = 0; i < mass_.size(); ++i) {
    const int b = root_body_ + static_cast<int>(i);
    const double* v = d->cvel + 6 * b;
    const double* x = d->xipos + 3 * b;
    const double off[3] = {x[0] - c[0], x[1] - c[1], x[2] - c[2]};
    double w[3];
    mju_cross(w, v, off);
    for (int k = 0; k < 3; ++k) v_com[k] += mass_[i] * (v[3 + k] + w[k]);
  }
  for (int k = 0; k < 3; ++k) v_com[k] /= total_mass_;
}

int BodyTerms::Residual(WalkResidual kind, const mjData* d, double* r) const {
  const double* p = d->qpos + root_qpos_;
  const double* q = p + 3;
  const double* v = d->qvel + root_dof_;  // world linear velocity, then body angular velocity
  switch (kind) {
    case WalkResidual::kBasePosition:
      for (int i = 0; i < 3; ++i) r[i] = p[i] - goal_[i];
      return 3;
    case WalkResidual::kOrientation: {
      const double dot =
          q[0] * quat_ref_[0] + q[1] * quat_ref_[1] + q[2] * quat_ref_[2] + q[3] * quat_ref_[3];
      r[0] = 1 - std::abs(dot);
      return 1;
    }
    case WalkResidual::kUpright:  // R_zz of the root's rotation, from its quaternion
      r[0] = 2 * (q[1] * q[1] + q[2] * q[2]);
      return 1;
    case WalkResidual::kForwardVelocity:
    case WalkResidual::kBodyVelocity: {
      double vb[3];
      BodyLinearVelocity(q, v, vb);
      if (kind == WalkResidual::kForwardVelocity) {
        r[0] = vb[0] - speed_;
        return 1;
      }
      r[0] = vb[1] - side_;
      r[1] = vb[2];
      for (int i = 0; i < 3; ++i) r[2 + i] = v[3 + i];
      return 5;
    }
    case WalkResidual::kComOverFeet: {
      const double* com = d->subtree_com + 3 * root_body_;
      double feet[3];
      FeetCentroid(d, feet);
      r[0] = com[0] - feet[0];
      r[1] = com[1] - feet[1];
      return 2;
    }
    case WalkResidual::kComVelocity:
      ComVelocity(d, r);
      return 3;
    case WalkResidual::kCapturePoint: {
      const double* com = d->subtree_com + 3 * root_body_;
      double vc[3];
      ComVelocity(d, vc);
      double feet[3];
      FeetCentroid(d, feet);
      // The pendulum's time constant; a centre of mass at or below its feet stops at once.
      const double h = std::max(com[2] - feet[2], 0.0);
      const double tau = gravity_ > 0 ? std::sqrt(h / gravity_) : 0.0;
      // Walking at the commanded speed the point leads the feet by speed * tau along the heading.
      const double lead = speed_ * tau;
      r[0] = com[0] + vc[0] * tau - feet[0] - lead * std::cos(yaw_ref_);
      r[1] = com[1] + vc[1] * tau - feet[1] - lead * std::sin(yaw_ref_);
      if (side_ != 0) {  // and by side * tau to the left of it
        r[0] += side_ * tau * std::sin(yaw_ref_);
        r[1] -= side_ * tau * std::cos(yaw_ref_);
      }
      return 2;
    }
    default:
      return 0;
  }
}

}  // namespace wbmppi
