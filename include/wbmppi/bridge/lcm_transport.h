#pragma once
/// @file
/// The bridge over LCM: the walk-these-ways / MIT Cheetah Go1 driver's messages (lcm/*.lcm,
/// channel names in messages.h), validated against the model's joint ranges (MessageLimits).

#include <cstdint>
#include <lcm/lcm-cpp.hpp>
#include <string>

#include "wbmppi/bridge/messages.h"
#include "wbmppi/bridge/transport.h"

namespace wbmppi {

/// True if the two string lengths of an encoded controller_status_lcmt (`size` bytes, hash
/// included) are at least 1 and inside the buffer: lcm-gen's decoder overflows on a negative one.
bool StatusStringsFit(const std::uint8_t* data, std::int64_t size);

/// The controller's end: states, IMU, mocap and operator commands in; targets and status out.
class LcmControllerTransport final : public ControllerTransport {
 public:
  /// Opens `url` (CheckBridgeUrl). Throws ConfigError or IoError.
  LcmControllerTransport(const std::string& url, const MessageLimits& limits);
  void SendTargets(const PdCommand& command, std::int64_t stamp_us, std::int64_t id) override;
  void SendStatus(const ControllerStatus& status) override;
  int Poll(double timeout_s, ControllerEvents& events) override;

 private:
  void OnLeg(const lcm::ReceiveBuffer*, const std::string&, const leg_control_data_lcmt* m);
  void OnImu(const lcm::ReceiveBuffer*, const std::string&, const state_estimator_lcmt* m);
  void OnMocap(const lcm::ReceiveBuffer*, const std::string&, const mocap_pose_lcmt* m);
  void OnCommand(const lcm::ReceiveBuffer*, const std::string&, const controller_command_lcmt* m);
  void Reject(StateChannel channel, const char* message, const char* field);

  lcm::LCM lcm_;
  MessageLimits limits_;
  ControllerEvents* events_ = nullptr;  // during Poll()
  SensorSample part_;
  pd_tau_targets_lcmt targets_{};
  std::string error_;  // the last rejection: "<channel>.<field>"
};

/// The robot's end: targets and status in; encoders, IMU and mocap out.
class LcmRobotTransport final : public RobotTransport {
 public:
  LcmRobotTransport(const std::string& url, const MessageLimits& limits);
  void SendJoints(const SensorSample& s, const double* tau_est, std::int64_t id) override;
  void SendImu(const SensorSample& s, const double* imu_quat, std::int64_t id) override;
  void SendMocap(const SensorSample& s, bool box_valid) override;
  int Poll(double timeout_s, RobotEvents& events) override;

 private:
  void OnTargets(const lcm::ReceiveBuffer*, const std::string&, const pd_tau_targets_lcmt* m);
  void OnStatus(const lcm::ReceiveBuffer* buffer, const std::string&);

  lcm::LCM lcm_;
  MessageLimits limits_;
  RobotEvents* events_ = nullptr;  // during Poll()
  leg_control_data_lcmt leg_{};
  state_estimator_lcmt imu_{};
  mocap_pose_lcmt mocap_{};
};

}  // namespace wbmppi
