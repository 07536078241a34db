#pragma once
/// @file
/// The bridge over ROS 1 (roscpp): profile unitree_legged speaks the Go1 ROS 1 driver's
/// unitree_legged_msgs/LowState (`bridge.ros1.low_state_topic`) and LowCmd (`low_cmd_topic`), 20
/// motor slots; profile ros_control speaks sensor_msgs/JointState and Imu in and a
/// JointGroupPositionController's std_msgs/Float64MultiArray out. Both take mocap poses as
/// geometry_msgs/PoseStamped and goals from RViz's /move_base_simple/goal, and publish the
/// estimated root on /tf, the plan as nav_msgs/Path, the sampled root paths as a
/// visualization_msgs/MarkerArray and the status as diagnostic_msgs/DiagnosticArray
/// (docs/DEPLOY.md has every topic).
///
/// Time on the wire: LowState.tick [ms] is the robot's clock; the command answering a state
/// carries that state's tick in LowCmd.reserve (the driver ignores it; the simulated robot's lock
/// step uses it). ros_control: the answered JointState's stamp in layout.dim[0].label. Messages
/// for RViz are stamped with ROS time (ros::Time::now()).
///
/// Lock step over ROS 1: each topic has its own TCP connection, so a state can overtake the mocap
/// pose (ros_control: the IMU) sent just before it. The simulated robot says what it sent with a
/// state (LowState.reserve bit 0: a mocap pose of the same stamp; ros_control: "imu" / "mocap" in
/// JointState.header.frame_id), and a lock-step controller holds the state until those have come.
/// A real driver leaves both empty: nothing is held.

#include <mujoco/mujoco.h>

#include <memory>

#include "wbmppi/bridge/bridge_config.h"
#include "wbmppi/bridge/transport.h"

namespace wbmppi {

/// True if this build has the ROS 1 transport (roscpp was found when it was configured).
bool HaveRos1();

/// The controller's end: node `bridge.ros1.controller_node`. Validates every message against
/// `model`'s actuated joints. Throws ConfigError (a profile, slot map or topic the model or ROS
/// cannot use; a build without ROS 1) or IoError (no ROS master within master_timeout_s).
std::unique_ptr<ControllerTransport> MakeRos1ControllerTransport(const BridgeConfig& config,
                                                                 const mjModel* model);

/// The robot's end (the simulated robot): node `bridge.ros1.robot_node`. Commands from a second
/// publisher, or with a bad frame or value, are rejected and counted, never applied.
std::unique_ptr<RobotTransport> MakeRos1RobotTransport(const BridgeConfig& config,
                                                       const mjModel* model);

/// One operator command on bridge.ros1.command_topic (std_msgs/String), as node "wbmppi_send",
/// once the controller subscribes (IoError after `timeout_s` without one or without a master).
void SendRos1OperatorCommand(const Ros1Config& config, OperatorCommand command, double timeout_s);

}  // namespace wbmppi
