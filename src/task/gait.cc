#include "wbmppi/task/gait.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "wbmppi/config/config_error.h"

namespace wbmppi {

double DefaultPhaseOffset(int leg) { return 0.5 * ((leg / 2 + leg % 2) % 2); }

std::array<double, 2> LegIk(double x, double z, double l1, double l2, double knee) {
  const double reach_min = std::abs(l1 - l2) + 1e-6;
  const double reach_max = l1 + l2 - 1e-6;
  double d = std::hypot(x, z);
  if (d < 1e-9) {
    x = 0;
    z = reach_min;
    d = reach_min;
  }
  const double dc = std::clamp(d, reach_min, reach_max);
  x *= dc / d;
  z *= dc / d;
  // Knee angle from the law of cosines; negative = knee behind the hip-foot line.
  const double cos_knee = (dc * dc - l1 * l1 - l2 * l2) / (2 * l1 * l2);
  const double bend = std::acos(std::clamp(cos_knee, -1.0, 1.0));
  const double calf = knee < 0 ? -bend : bend;
  // Foot = (-l1 sin a - l2 sin(a + calf), l1 cos a + l2 cos(a + calf)) with a = thigh.
  const double alpha = std::atan2(-x, z);  // direction of the foot from the thigh joint
  const double beta = std::atan2(-l2 * std::sin(calf), l1 + l2 * std::cos(calf));
  return {alpha + beta, calf};
}

std::array<double, 2> LegFk(double thigh, double calf, double l1, double l2) {
  return {-l1 * std::sin(thigh) - l2 * std::sin(thigh + calf),
          l1 * std::cos(thigh) + l2 * std::cos(thigh + calf)};
}

TrotGait::TrotGait(const GaitConfig& timing, GaitModel model)
    : config_(timing), model_(std::move(model)) {
  for (int i = 0; i < joints() && i < kMaxJoints; ++i) stand_[i] = model_.home[i];
}

double TrotGait::Phase(int leg, double t) const {
  const double p = t / config_.cycle_s + model_.legs[leg].phase_offset;
  return p - std::floor(p);
}

std::array<double, 2> TrotGait::Foot(int leg, double t, double v, double depth_offset) const {
  const double depth = model_.legs[leg].stance_height + depth_offset;
  const double phase = Phase(leg, t);
  const double half_stride = 0.5 * v * stance_time();  // Raibert touchdown offset
  if (phase < config_.duty) {
    const double s = phase / config_.duty;
    return {half_stride * (1 - 2 * s), depth};
  }
  const double s = (phase - config_.duty) / (1 - config_.duty);
  const double lift = config_.swing_height * (1 - std::abs(2 * s - 1));
  return {half_stride * (2 * s - 1), depth - lift};
}

double TrotGait::SwingLift(int leg, double t) const {
  const double phase = Phase(leg, t);
  if (phase < config_.duty) return 0.0;
  const double s = (phase - config_.duty) / (1 - config_.duty);
  return config_.swing_height * (1 - std::abs(2 * s - 1));
}

JointTargets TrotGait::Targets(double t, double v, const double* depth_offsets, double pitch,
                               double lateral, double yaw_rate) const {
  // The level foot vector expressed in a root frame rotated by `pitch` about y (inverse rotation).
  const double c = config_.level_feet ? std::cos(pitch) : 1.0;
  const double s = config_.level_feet ? std::sin(pitch) : 0.0;
  JointTargets q = stand_;
  for (int leg = 0; leg < legs(); ++leg) {
    const TrotLeg& l = model_.legs[leg];
    const auto level = Foot(leg, t, v, depth_offsets ? depth_offsets[leg] : 0.0);
    const double x = c * level[0] + s * level[1];
    double z = c * level[1] - s * level[0];
    if (lateral != 0 && l.hip_roll >= 0) {
      // Sideways as forwards: the same stride profile for the lateral speed. The leg rolls by
      // phi about the root's x axis (positive: the foot to +y); the leg's plane then holds the
      // foot sqrt(z^2 + y^2) from the hip.
      // A hinge whose axis leans from x (its x component c) turns the leg's roll by asin(c sin
      // angle): the angle that rolls by phi is asin(sin phi / c). Two geoms of one foot share its
      // joints, so the targets are set from the standing pose, not added to.
      const double y = Foot(leg, t, lateral)[0];
      const double phi = std::atan2(y, z);
      auto angle = [phi](double c) { return std::asin(std::clamp(std::sin(phi) / c, -1.0, 1.0)); };
      q[l.hip_roll] = stand_[l.hip_roll] + angle(l.hip_roll_x);
      if (l.ankle_roll >= 0) q[l.ankle_roll] = stand_[l.ankle_roll] - angle(l.ankle_roll_x);
      z = std::hypot(z, y);
    }
    if (yaw_rate != 0 && l.hip_yaw >= 0)  // the foot's yaw about the hip, as its stride
      q[l.hip_yaw] = stand_[l.hip_yaw] + Foot(leg, t, yaw_rate)[0] / l.hip_yaw_z;
    const auto angles = LegIk(x, z, l.thigh_length, l.calf_length, l.knee);
    q[l.actuator[1]] = l.axis_sign[0] * angles[0];
    q[l.actuator[2]] = l.axis_sign[1] * angles[1];
    if (l.ankle >= 0) q[l.ankle] = l.ankle_axis_sign * (l.foot_pitch - angles[0] - angles[1]);
  }
  return q;
}

}  // namespace wbmppi
