#pragma once
// The DDS transport's ros2_control profile: any robot whose ROS 2 driver runs ros2_control with a
// joint_state_broadcaster (sensor_msgs/JointState), an IMU broadcaster (sensor_msgs/Imu) and a
// forward position controller (std_msgs/Float64MultiArray of joint targets). The driver's own
// joint servos hold the targets, so only positions go out: no gains, velocities or torques.
// Private to the bridge (dds_transport.h builds it for bridge.dds.profile: ros2_control).

#include <mujoco/mujoco.h>

#include <memory>

#include "wbmppi/bridge/bridge_config.h"
#include "wbmppi/bridge/transport.h"

namespace wbmppi {

/// JointState + Imu + mocap in (joints matched by the model's joint names), targets and status
/// out. The answered state's stamp travels as the text stamp_us=N in the label of the command
/// layout's first dimension, which forward_command_controller ignores.
std::unique_ptr<ControllerTransport> MakeRos2ControlControllerTransport(const DdsConfig& c,
                                                                        const mjModel* model);

/// The simulated ros2_control robot: JointState, Imu and mocap out; targets in (one per actuator,
/// finite and within the joint range, else rejected), applied with the model's own servo gains.
/// Throws ConfigError unless every actuator is a position servo.
std::unique_ptr<RobotTransport> MakeRos2ControlRobotTransport(const DdsConfig& c,
                                                              const mjModel* model);

}  // namespace wbmppi
