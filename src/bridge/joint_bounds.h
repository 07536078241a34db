#pragma once
// What the DDS and ROS 1 transports check messages against, whatever their wire types: the
// model's joint ranges and the configured bounds, the joints matched by name, and the servo gains
// of a robot that takes positions only. Private to the bridge.

#include <mujoco/mujoco.h>

#include <array>
#include <string>
#include <vector>

#include "wbmppi/bridge/messages.h"
#include "wbmppi/estimation/sensors.h"

namespace wbmppi {

// Joint ranges (widened by a tolerance) and the limits of a model's actuated joints.
struct JointBounds {
  int joints = 0;
  std::array<double, kMaxJoints> q_lo{}, q_hi{};
  MessageLimits limits;  // the other bounds (velocities, torques, gains, IMU)
};
JointBounds BoundsOf(const mjModel* m, double kp_max, double kd_max, double tau_max,
                     double tolerance_rad = 0.2);

inline bool Within(double x, double lo, double hi) { return x >= lo && x <= hi; }  // not NaN
template <class T>
bool AllWithin(const T* x, int n, double lo, double hi) {
  for (int i = 0; i < n; ++i)
    if (!Within(x[i], lo, hi)) return false;
  return true;
}

// The names of the joints the model's actuators drive, in actuator order. ConfigError naming
// `field` for an unnamed joint or more than kMaxJoints actuators.
std::vector<std::string> JointNames(const mjModel* m, const std::string& field);

// Each actuator's servo gains (ActuatorServoGains). ConfigError naming `field` for an actuator
// that is no position servo (a robot that takes joint positions only cannot drive it).
struct ServoGains {
  std::array<double, kMaxJoints> kp{}, kd{};
};
ServoGains ServoGainsOf(const mjModel* m, const std::vector<std::string>& names,
                        const std::string& field);

}  // namespace wbmppi
