#pragma once
/// @file
/// The bridge's LCM messages: channel names, conversions to and from wbmppi types, and validation.
/// The wire format is the Go1 driver's (lcm/*.lcm): its joint and foot counts are the arrays'
/// sizes, and the joint order on the wire is the model's actuator order.

#include <mujoco/mujoco.h>

#include <array>
#include <cmath>
#include <cstdint>

#include "controller_command_lcmt.hpp"
#include "controller_status_lcmt.hpp"
#include "leg_control_data_lcmt.hpp"
#include "mocap_pose_lcmt.hpp"
#include "pd_tau_targets_lcmt.hpp"
#include "state_estimator_lcmt.hpp"
#include "wbmppi/bridge/bridge_config.h"
#include "wbmppi/bridge/transport.h"
#include "wbmppi/estimation/sensors.h"
#include "wbmppi/safety/pd_command.h"

namespace wbmppi {

/// Channel names: the first three as the walk-these-ways / MIT Cheetah Go1 driver uses them.
namespace channel {
inline constexpr const char* kTargets = "pd_plustau_targets";
inline constexpr const char* kLegData = "leg_control_data";
inline constexpr const char* kStateEstimator = "state_estimator_data";
inline constexpr const char* kMocap = "wbmppi_mocap";
inline constexpr const char* kStatus = "wbmppi_status";
inline constexpr const char* kCommand = "wbmppi_command";
}  // namespace channel

/// Joints and feet the driver messages carry (sizes of leg_control_data_lcmt::q and of
/// state_estimator_lcmt::contact_estimate).
inline constexpr int kMessageJoints =
    static_cast<int>(sizeof(leg_control_data_lcmt::q) / sizeof(leg_control_data_lcmt::q[0]));
inline constexpr int kMessageFeet =
    static_cast<int>(sizeof(state_estimator_lcmt::contact_estimate) /
                     sizeof(state_estimator_lcmt::contact_estimate[0]));
static_assert(kMessageJoints <= kMaxJoints && kMessageFeet <= kMaxFeet);

/// What a valid message may hold. Anything else (NaN, inf, out of range) is rejected.
/// True if q (w x y z, any float type) is finite and its norm within `tolerance` of 1.
template <class T>
bool UnitQuat(const T* q, double tolerance) {
  double n2 = 0;
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(q[i])) return false;
    n2 += double(q[i]) * double(q[i]);
  }
  return std::abs(std::sqrt(n2) - 1.0) <= tolerance;
}

/// Roll, pitch and yaw [rad] of an attitude (w x y z), as the robots' IMU messages carry them.
void RollPitchYaw(const double* quat, float rpy[3]);

struct MessageLimits {
  std::array<double, kMessageJoints> q_lo{}, q_hi{};  ///< joint range +- tolerance [rad]
  double qd_max = 60;                                 ///< |joint velocity| [rad/s]
  double tau_max = 100;               ///< |torque| (estimate and feed-forward) [N m]
  double kp_max = 200, kd_max = 20;   ///< gains
  double omega_max = 50;              ///< |angular velocity| per axis [rad/s]
  double accel_max = 300;             ///< |specific force| per axis [m/s^2]
  double quat_norm_tolerance = 0.05;  ///< | |q| - 1 |
  double position_max = 1000;         ///< |mocap position| per axis [m]

  /// Joint ranges from the model's actuated joints, widened by tolerance_rad. Throws ConfigError
  /// unless the model has exactly kMessageJoints actuators.
  static MessageLimits FromModel(const mjModel* m, double tolerance_rad = 0.2);
};

/// Each returns nullptr for a valid message, else a static string naming the bad field. Targets:
/// q_des must be finite, and inside the joint range (+- tolerance) for joints with kp > 0.
const char* Check(const pd_tau_targets_lcmt& m, const MessageLimits& l);
const char* Check(const leg_control_data_lcmt& m, const MessageLimits& l);
const char* Check(const state_estimator_lcmt& m, const MessageLimits& l);
const char* Check(const mocap_pose_lcmt& m, const MessageLimits& l);
const char* Check(const controller_command_lcmt& m);

void ToMessage(const PdCommand& c, std::int64_t timestamp_us, std::int64_t id,
               pd_tau_targets_lcmt* out);
PdCommand FromMessage(const pd_tau_targets_lcmt& m);

/// A sensor sample as the robot's driver would publish it: encoders and torques [N m], IMU (with
/// the onboard attitude estimate imu_quat, w x y z), mocap.
void ToMessages(const SensorSample& s, const double* tau_est, const double* imu_quat,
                std::int64_t id, leg_control_data_lcmt* leg, state_estimator_lcmt* imu,
                mocap_pose_lcmt* mocap);
/// Fills the joint fields of a SensorSample (time from the timestamp).
void FromMessage(const leg_control_data_lcmt& m, SensorSample* s);
/// Fills gyro, accel and contact.
void FromMessage(const state_estimator_lcmt& m, SensorSample* s);
/// Fills the mocap fields and sets s->mocap.
void FromMessage(const mocap_pose_lcmt& m, SensorSample* s);

}  // namespace wbmppi
