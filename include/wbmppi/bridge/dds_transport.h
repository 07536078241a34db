#pragma once
/// @file
/// The bridge over DDS (Eclipse Cyclone DDS 0.10, its C API): Unitree's low-level messages on
/// `bridge.dds.lowstate_topic` / `lowcmd_topic` (profile unitree_go: Go2, B2, 20 motor slots;
/// unitree_hg: G1, H1-2, 35 slots; types from idl/*.idl), the command's crc as the robot checks
/// it, mocap poses as geometry_msgs/PoseStamped and the controller's status as
/// diagnostic_msgs/DiagnosticArray, under ROS 2's DDS names (docs/DEPLOY.md has every topic).
///
/// Time on the wire: LowState_.tick [ms] is the robot's clock; the command answering a state
/// carries that state's tick in LowCmd_.reserve (the robot ignores it; the simulated robot's lock
/// step uses it). The simulated robot's states must therefore be at least 1 ms apart.

#include <mujoco/mujoco.h>

#include <memory>

#include "wbmppi/bridge/bridge_config.h"
#include "wbmppi/bridge/transport.h"

namespace wbmppi {

/// The controller's end: LowState_ and mocap poses in; LowCmd_ and status out. Validates every
/// sample against `model`'s actuated joints (ranges, velocities, torques, a unit quaternion).
/// Throws ConfigError (a profile or slot map the model does not fit) or IoError (DDS refused).
std::unique_ptr<ControllerTransport> MakeDdsControllerTransport(const BridgeConfig& config,
                                                                const mjModel* model);

/// The robot's end (the simulated robot): LowCmd_ in (head, level flag, crc, one publisher,
/// values: anything else rejected and counted, never applied) and status; LowState_ and mocap out.
std::unique_ptr<RobotTransport> MakeDdsRobotTransport(const BridgeConfig& config,
                                                      const mjModel* model);

/// One operator command on bridge.dds.command_topic (std_msgs/String) once a controller reads it
/// (IoError after `timeout_s` without one).
void SendDdsOperatorCommand(const DdsConfig& config, OperatorCommand command, double timeout_s);

}  // namespace wbmppi
