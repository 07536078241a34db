#include "joint_bounds.h"

#include <cmath>

#include "wbmppi/config/config_error.h"
#include "wbmppi/robot/robot_description.h"

namespace wbmppi {

JointBounds BoundsOf(const mjModel* m, double kp_max, double kd_max, double tau_max,
                     double tolerance_rad) {
  JointBounds b;
  b.joints = m->nu;
  b.limits.kp_max = kp_max;
  b.limits.kd_max = kd_max;
  b.limits.tau_max = tau_max;
  for (int i = 0; i < m->nu && i < kMaxJoints; ++i) {
    const int jnt = m->actuator_trnid[2 * i];
    b.q_lo[i] = (m->jnt_limited[jnt] ? m->jnt_range[2 * jnt] : -M_PI) - tolerance_rad;
    b.q_hi[i] = (m->jnt_limited[jnt] ? m->jnt_range[2 * jnt + 1] : M_PI) + tolerance_rad;
  }
  return b;
}

std::vector<std::string> JointNames(const mjModel* m, const std::string& field) {
  if (m->nu > kMaxJoints)
    throw ConfigError("field '" + field + "': carries at most " + std::to_string(kMaxJoints) +
                      " joints; the model has " + std::to_string(m->nu) + " actuators");
  std::vector<std::string> names;
  for (int i = 0; i < m->nu; ++i) {
    const char* n = mj_id2name(m, mjOBJ_JOINT, m->actuator_trnid[2 * i]);
    if (!n || !*n)
      throw ConfigError("field '" + field + "': joints are matched by name; the joint of " +
                        "actuator " + std::to_string(i) + " has none");
    names.emplace_back(n);
  }
  return names;
}

ServoGains ServoGainsOf(const mjModel* m, const std::vector<std::string>& names,
                        const std::string& field) {
  ServoGains g;
  for (int i = 0; i < m->nu; ++i) {
    if (!ActuatorIsServo(m, i))
      throw ConfigError("field '" + field + "': the robot takes joint positions only; actuator " +
                        std::to_string(i) + " ('" + names[i] +
                        "') is not a position servo (robot.motor_pd makes one of a motor)");
    ActuatorServoGains(m, i, &g.kp[i], &g.kd[i]);
  }
  return g;
}

}  // namespace wbmppi
