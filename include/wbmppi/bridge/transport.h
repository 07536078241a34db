#pragma once
/// @file
/// The two ends of the robot bridge, whatever carries its messages: what the controller node and
/// the simulated robot node send and receive, as wbmppi values. A transport converts them to and
/// from its wire types and validates what arrives (an invalid message is reported, never
/// delivered). LCM (the Go1 driver's messages, lcm_transport.h), DDS (Unitree's current robots
/// and ROS 2, dds_transport.h) and ROS 1 (ros1_transport.h) implement it, and
/// `MakeControllerTransport` / `MakeRobotTransport` build the one `bridge.transport` names.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>

#include "wbmppi/bridge/bridge_config.h"
#include "wbmppi/estimation/sensors.h"
#include "wbmppi/planner/root_paths.h"
#include "wbmppi/safety/pd_command.h"

namespace wbmppi {

/// A time [s] as the bridge's stamps carry it [us], rounded.
inline std::int64_t ToMicros(double seconds) {
  return static_cast<std::int64_t>(seconds * 1e6 + (seconds >= 0 ? 0.5 : -0.5));
}

/// The messages a controller receives from the robot side.
enum class StateChannel { kJoints, kImu, kMocap, kOperator };
/// Operator commands (wbmppi send; over DDS and ROS 1 a std_msgs/String with the name).
enum class OperatorCommand : std::int8_t { kDamp = 1, kStop = 2, kResume = 3 };
inline constexpr std::pair<const char*, OperatorCommand> kOperatorCommandNames[] = {
    {"damp", OperatorCommand::kDamp},
    {"stop", OperatorCommand::kStop},
    {"resume", OperatorCommand::kResume}};
/// The command a name stands for ("damp", "stop", "resume"); false for any other name.
inline bool ParseOperatorCommand(const std::string& name, OperatorCommand* command) {
  for (const auto& [n, c] : kOperatorCommandNames)
    if (name == n) return *command = c, true;
  return false;
}
/// The name of a command.
inline const char* OperatorCommandName(OperatorCommand command) {
  for (const auto& [n, c] : kOperatorCommandNames)
    if (c == command) return n;
  return "";
}

/// The controller node's mode and health, for anyone listening.
struct ControllerStatus {
  std::int64_t timestamp_us = 0;  ///< robot time [us]
  int mode = 0;                   ///< SafetyMode
  std::string reason;             ///< of the last mode change
  double planning_rate_hz = 0;
  std::int64_t iterations = 0, overruns = 0, rejected = 0;
  int phase = 0, phases_completed = 0;
  std::string last_error;
  /// The last phase's goal (x, y) [m] the controller plans for: the config's until a navigation
  /// goal (/goal_pose, /move_base_simple/goal) moves it. has_goal false when the message carries
  /// none (LCM's controller_status_lcmt: no goal input, so the config's).
  bool has_goal = false;
  std::array<double, 2> final_goal{};
};

/// What a controller transport delivers, on the thread that calls Poll(). Each part fills only
/// its own fields of a SensorSample: joints the time, q and qd, IMU gyro, accel and contact,
/// mocap the mocap pose (and sets `mocap`) and, if `box_valid`, the box's position.
class ControllerEvents {
 public:
  virtual ~ControllerEvents() = default;
  virtual void OnJoints(const SensorSample& part, std::int64_t stamp_us) = 0;
  virtual void OnImu(const SensorSample& part, std::int64_t stamp_us) = 0;
  virtual void OnMocap(const SensorSample& part, bool box_valid, std::int64_t stamp_us) = 0;
  virtual void OnOperator(OperatorCommand command) = 0;
  /// A navigation goal [m] in the world frame (DDS: RViz2's /goal_pose): walk there and stand.
  virtual void OnGoal(double x, double y) { (void)x, (void)y; }
  /// A message that failed validation; `field` names the message and what was wrong in it.
  virtual void OnRejected(StateChannel channel, const char* field) = 0;
};

class ControllerTransport {
 public:
  virtual ~ControllerTransport() = default;
  /// Joint PD targets answering the state stamped `stamp_us` (robot time).
  virtual void SendTargets(const PdCommand& command, std::int64_t stamp_us, std::int64_t id) = 0;
  virtual void SendStatus(const ControllerStatus& status) = 0;
  /// The estimated root pose (position [m], attitude w x y z) at robot time `stamp_us`, for
  /// visualisation (DDS and ROS 1: /tf). Transports without such a message ignore it.
  virtual void SendEstimate(const double* position, const double* quat, std::int64_t stamp_us) {
    (void)position, (void)quat, (void)stamp_us;
  }
  /// True if the transport publishes plans (SendPlan); the controller then has the planner record
  /// its root paths.
  virtual bool WantsPlans() const { return false; }
  /// The newest iteration's root paths (sample 0: the nominal plan rolled out from the state it
  /// planned from) at robot time `stamp_us`, for visualisation (ROS 1: nav_msgs/Path and a
  /// MarkerArray).
  virtual void SendPlan(const RootPaths& paths, std::int64_t stamp_us) {
    (void)paths, (void)stamp_us;
  }
  /// Delivers what has arrived to `events`, waiting up to `timeout_s` [s] for the first message
  /// (0: only what is queued). Returns the number of messages handled.
  virtual int Poll(double timeout_s, ControllerEvents& events) = 0;
};

/// What a robot transport delivers, on the thread that calls Poll().
class RobotEvents {
 public:
  virtual ~RobotEvents() = default;
  /// Valid targets answering the state stamped `stamp_us`.
  virtual void OnTargets(const PdCommand& command, std::int64_t stamp_us) = 0;
  virtual void OnTargetsRejected(const char* field) = 0;
  virtual void OnStatus(const ControllerStatus& status) = 0;
};

class RobotTransport {
 public:
  virtual ~RobotTransport() = default;
  /// The encoders (time, q, qd of `s`) and the joint torques [N m] (kMaxJoints values).
  virtual void SendJoints(const SensorSample& s, const double* tau_est, std::int64_t id) = 0;
  /// The IMU (gyro, accel, contact of `s`) with the onboard attitude estimate (w x y z).
  virtual void SendImu(const SensorSample& s, const double* imu_quat, std::int64_t id) = 0;
  /// The mocap pose of `s` (and the box's, if box_valid).
  virtual void SendMocap(const SensorSample& s, bool box_valid) = 0;
  /// As ControllerTransport::Poll.
  virtual int Poll(double timeout_s, RobotEvents& events) = 0;
};

/// Sends one operator command to the controller over bridge.transport (LCM: wbmppi_command; DDS
/// and ROS 1: std_msgs/String on the command topic), waiting up to `timeout_s` [s] for the
/// controller to be there (DDS and ROS 1 deliver only to a matched subscriber). Throws IoError if
/// none is found, ConfigError for a config the transport cannot use.
void SendOperatorCommand(const BridgeConfig& config, OperatorCommand command, double timeout_s);

/// The transports bridge.transport names, validating against `model`'s actuated joints. Throw
/// ConfigError (a URL or model the transport cannot use) or IoError (it cannot be opened).
std::unique_ptr<ControllerTransport> MakeControllerTransport(const BridgeConfig& config,
                                                             const mjModel* model);
std::unique_ptr<RobotTransport> MakeRobotTransport(const BridgeConfig& config,
                                                   const mjModel* model);

}  // namespace wbmppi
