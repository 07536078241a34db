#pragma once
/// @file
/// Settings of the robot bridge: transport (LCM, DDS or ROS 1), robot node, controller node and
/// safety layer.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "wbmppi/config/config_error.h"
#include "wbmppi/config/fields.h"
#include "wbmppi/robot/robot_description.h"
#include "wbmppi/safety/safety_supervisor.h"

namespace wbmppi {

/// The robot node (`wbmppi sim-robot`): plant-backed robot with its own watchdog, plus fault
/// injection for tests.
struct RobotNodeConfig {
  double command_timeout_s = 0.05;  ///< no valid targets for longer -> damping (latched)
  bool wait_for_controller = true;  ///< plant paused until the first valid targets arrive
  double wait_timeout_s = 60.0;     ///< give up (exit 3) if no targets arrive within this [s]
  std::uint64_t seed = 11;          ///< fault-injection random stream
  double state_drop_probability =
      0;  ///< each state/IMU/mocap message dropped with this probability
  double state_pause_start_s =
      -1;                      ///< all state messages withheld from this plant time... (< 0: never)
  double state_pause_s = 0.3;  ///< ...for this long [s]
  int corrupt_every = 0;       ///< every n-th state step sends one corrupted message (0 = never)
  /// bridge.lock_step: a state's messages are sent again after this long [s] without the reply
  /// (a dropped or rejected message)...
  double lock_step_resend_s = 0.02;
  /// ...and after this long [s] the robot stops waiting and runs on the wall clock again, where
  /// its command watchdog decides (a controller that died).
  double lock_step_timeout_s = 2.0;
};

template <class V>
void Visit(V& v, RobotNodeConfig& c) {
  v.Double("command_timeout_s", c.command_timeout_s, 1e-3, 10.0);
  v.Bool("wait_for_controller", c.wait_for_controller);
  v.Double("wait_timeout_s", c.wait_timeout_s, 0.1, 3600.0);
  v.UInt64("seed", c.seed);
  v.Double("state_drop_probability", c.state_drop_probability, 0.0, 0.95);
  v.Double("state_pause_start_s", c.state_pause_start_s, -1.0, 1e6);
  v.Double("state_pause_s", c.state_pause_s, 0.0, 1e6);
  v.Int("corrupt_every", c.corrupt_every, 0, 1000000);
  v.Double("lock_step_resend_s", c.lock_step_resend_s, 1e-3, 10.0);
  v.Double("lock_step_timeout_s", c.lock_step_timeout_s, 0.01, 600.0);
}

/// The controller node (`wbmppi control`).
struct ControllerNodeConfig {
  /// Joint stiffness [N m/rad] and damping [N m s/rad] sent with the targets: empty, each joint's
  /// own servo gains from the model (RobotDescription kp, kd: the Go1's 55 and 3); one value,
  /// every joint; one per actuator, in actuator order.
  std::vector<double> kp, kd;
  double control_rate_hz = 500;  ///< targets published at this rate
  double status_rate_hz = 10;    ///< status published at this rate (and on every mode change)
  /// The estimated root pose published at this rate of robot time (DDS: /tf); 0 = never.
  double estimate_rate_hz = 50;
  /// The plan's root path (DDS and ROS 1: nav_msgs/Path) and the sampled root paths (ROS 1: a
  /// MarkerArray) at this rate of robot time; 0 = never.
  double plan_rate_hz = 10;
  int plan_stride = 2;    ///< rollout steps between a path's points
  double duration_s = 0;  ///< exit after this much wall time (0 = run until stopped)
  int corrupt_every = 0;  ///< fault injection: every n-th targets message has a NaN
};

template <class V>
void Visit(V& v, ControllerNodeConfig& c) {
  v.Doubles("kp", c.kp, 0, kMaxJoints, 0.0, 1000.0);
  v.Doubles("kd", c.kd, 0, kMaxJoints, 0.0, 100.0);
  v.Double("control_rate_hz", c.control_rate_hz, 1.0, 5000.0);
  v.Double("status_rate_hz", c.status_rate_hz, 0.1, 1000.0);
  v.Double("estimate_rate_hz", c.estimate_rate_hz, 0.0, 1000.0);
  v.Double("plan_rate_hz", c.plan_rate_hz, 0.0, 1000.0);
  v.Int("plan_stride", c.plan_stride, 1, 1000);
  v.Double("duration_s", c.duration_s, 0.0, 1e6);
  v.Int("corrupt_every", c.corrupt_every, 0, 1000000);
}

/// The gains bridge.controller.kp / kd give each of `robot`'s joints. Throws ConfigError naming
/// the field unless it has 0, 1 or robot.joints() values.
inline void BridgeGains(const ControllerNodeConfig& c, const RobotDescription& robot,
                        std::array<double, kMaxJoints>* kp, std::array<double, kMaxJoints>* kd) {
  const int n = robot.joints();
  auto fill = [n](const std::vector<double>& given, const std::vector<double>& model,
                  const char* field, std::array<double, kMaxJoints>* out) {
    const int size = static_cast<int>(given.size());
    if (size != 0 && size != 1 && size != n)
      throw ConfigError(std::string("field 'bridge.controller.") + field + "': " +
                        std::to_string(size) + " values; allowed: none (the model's gains), one " +
                        "(every joint) or " + std::to_string(n) + " (one per actuator)");
    out->fill(0);
    for (int j = 0; j < n; ++j) (*out)[j] = size == 0 ? model[j] : given[size == 1 ? 0 : j];
  };
  fill(c.kp, robot.kp, "kp", kp);
  fill(c.kd, robot.kd, "kd", kd);
}

/// What carries the bridge's messages.
enum class TransportKind { kLcm, kDds, kRos1 };
inline const EnumNames<TransportKind>& TransportKindNames() {
  static const EnumNames<TransportKind> names = {
      {"lcm", TransportKind::kLcm}, {"dds", TransportKind::kDds}, {"ros1", TransportKind::kRos1}};
  return names;
}

/// Which robot's low-level messages the DDS transport speaks on its lowstate / lowcmd topics.
enum class DdsProfile { kUnitreeGo, kUnitreeHg, kRos2Control };
inline const EnumNames<DdsProfile>& DdsProfileNames() {
  static const EnumNames<DdsProfile> names = {{"unitree_go", DdsProfile::kUnitreeGo},
                                              {"unitree_hg", DdsProfile::kUnitreeHg},
                                              {"ros2_control", DdsProfile::kRos2Control}};
  return names;
}

/// bridge.transport: dds (Eclipse Cyclone DDS; docs/DEPLOY.md). Topic names are DDS names: ROS 2
/// topic /x is DDS topic rt/x.
struct DdsConfig {
  /// unitree_go: Go2, B2; unitree_hg: G1, H1-2; ros2_control: any robot with a ROS 2 driver
  /// (JointState and Imu in, a forward position controller's Float64MultiArray out)
  DdsProfile profile = DdsProfile::kUnitreeGo;
  /// DDS domain (Unitree's robots and ROS 2 default to 0). Above 101 its ports (7400 + 250 id)
  /// enter Linux's ephemeral port range and may collide with other sockets, as ROS 2 warns.
  int domain_id = 0;
  std::string
      interface;  ///< network interface (e.g. eth0, lo); empty: CYCLONEDDS_URI or Cyclone's choice
  bool reliable = true;    ///< reliable (ROS 2's default QoS) or best effort
  int history_depth = 10;  ///< keep-last depth (ROS 2's default 10)
  /// The motor slot (index into motor_cmd / motor_state) of each actuator, in actuator order;
  /// empty: actuator i in slot i (the Go2's FR, FL, RR, RL x hip, thigh, calf).
  std::vector<int> motor_slots;
  int contact_threshold = 20;  ///< LowState_.foot_force above this counts as contact (raw units)
  std::string lowstate_topic = "rt/lowstate";
  std::string lowcmd_topic = "rt/lowcmd";
  std::string mocap_topic = "rt/mocap/robot/pose";  ///< the root's pose (geometry_msgs/PoseStamped)
  std::string box_topic = "rt/mocap/box/pose";      ///< the task object's pose, if it has one
  std::string status_topic = "rt/wbmppi/status";    ///< diagnostic_msgs/DiagnosticArray
  /// Goals (geometry_msgs/PoseStamped in world_frame, RViz2's "2D Goal Pose"): walk to its x, y
  /// and stand there (GoalSequence::Navigate).
  std::string goal_topic = "rt/goal_pose";
  /// The estimated root pose as tf2_msgs/TFMessage: world_frame -> base_frame.
  std::string tf_topic = "rt/tf";
  /// The plan's root path as nav_msgs/Path (the nominal rollout, at
  /// bridge.controller.plan_rate_hz).
  std::string plan_topic = "rt/wbmppi/plan";
  /// Operator commands in (std_msgs/String: damp, stop or resume; wbmppi send --transport dds).
  std::string command_topic = "rt/wbmppi/command";
  std::string world_frame = "world", base_frame = "base";
  /// ros2_control: joint_state_broadcaster's sensor_msgs/JointState (joints matched by the model's
  /// joint names), an IMU broadcaster's sensor_msgs/Imu, and the joint position targets as
  /// std_msgs/Float64MultiArray in actuator order (the controller's `joints` parameter).
  std::string joint_states_topic = "rt/joint_states";
  std::string imu_topic = "rt/imu_sensor_broadcaster/imu";
  std::string commands_topic = "rt/forward_position_controller/commands";
  /// Validation bounds on both ends (a sample outside them is rejected, never applied): gains
  /// and |torque| [N m] (targets' feed-forward, states' estimate). Wide enough for humanoids
  /// (H1's knees: 360 N m); they catch garbage, the safety layer limits what is applied.
  double kp_max = 500, kd_max = 50, tau_max = 400;
  /// Fault injection (controller): every n-th LowCmd_ is sent with a wrong crc (0 = never).
  int corrupt_crc_every = 0;
};

template <class V>
void Visit(V& v, DdsConfig& c) {
  v.Enum("profile", c.profile, DdsProfileNames());
  v.Int("domain_id", c.domain_id, 0, 232);
  v.String("interface", c.interface);
  v.Bool("reliable", c.reliable);
  v.Int("history_depth", c.history_depth, 1, 1000);
  v.Ints("motor_slots", c.motor_slots, 0, kMaxJoints, 0, 34);
  v.Int("contact_threshold", c.contact_threshold, 0, 32767);
  v.String("lowstate_topic", c.lowstate_topic);
  v.String("lowcmd_topic", c.lowcmd_topic);
  v.String("mocap_topic", c.mocap_topic);
  v.String("box_topic", c.box_topic);
  v.String("status_topic", c.status_topic);
  v.String("goal_topic", c.goal_topic);
  v.String("tf_topic", c.tf_topic);
  v.String("plan_topic", c.plan_topic);
  v.String("command_topic", c.command_topic);
  v.String("world_frame", c.world_frame);
  v.String("base_frame", c.base_frame);
  v.String("joint_states_topic", c.joint_states_topic);
  v.String("imu_topic", c.imu_topic);
  v.String("commands_topic", c.commands_topic);
  v.Double("kp_max", c.kp_max, 0, 10000);
  v.Double("kd_max", c.kd_max, 0, 1000);
  v.Double("tau_max", c.tau_max, 0, 10000);
  v.Int("corrupt_crc_every", c.corrupt_crc_every, 0, 1000000);
}

/// Which robot's messages the ROS 1 transport speaks.
enum class Ros1Profile { kUnitreeLegged, kRosControl };
inline const EnumNames<Ros1Profile>& Ros1ProfileNames() {
  static const EnumNames<Ros1Profile> names = {{"unitree_legged", Ros1Profile::kUnitreeLegged},
                                               {"ros_control", Ros1Profile::kRosControl}};
  return names;
}

/// bridge.transport: ros1 (roscpp; docs/DEPLOY.md has every topic). Names are ROS 1 graph names,
/// resolved in the node's namespace.
struct Ros1Config {
  /// unitree_legged: the Go1's ROS 1 driver (unitree_legged_real: unitree_legged_msgs/LowState on
  /// low_state in, LowCmd on low_cmd out, 20 motor slots); ros_control: any robot with a ROS 1
  /// driver (sensor_msgs/JointState and Imu in, a JointGroupPositionController's
  /// std_msgs/Float64MultiArray out).
  Ros1Profile profile = Ros1Profile::kUnitreeLegged;
  /// The ROS master (http://host:port); empty: ROS_MASTER_URI, else http://localhost:11311.
  std::string master_uri;
  double master_timeout_s = 10;  ///< wait this long for the master at start, then exit (IoError)
  std::string controller_node = "wbmppi_controller";  ///< node names: one node per name
  std::string robot_node = "wbmppi_sim_robot";
  int queue_size = 10;      ///< subscriber and publisher queues
  bool tcp_nodelay = true;  ///< TCPROS without Nagle's delay (small messages at 500 Hz)
  /// The motor slot (index into motorCmd / motorState) of each actuator, in actuator order;
  /// empty: actuator i in slot i (the Go1's FR, FL, RR, RL x hip, thigh, calf).
  std::vector<int> motor_slots;
  int contact_threshold = 20;  ///< LowState.footForce above this counts as contact (raw units)
  std::string low_state_topic = "low_state", low_cmd_topic = "low_cmd";
  /// ros_control: joint_state_controller's JointState (joints matched by the model's joint
  /// names), imu_sensor_controller's Imu, and the joint position targets in actuator order.
  std::string joint_states_topic = "/joint_states", imu_topic = "/imu";
  std::string commands_topic = "/joint_group_position_controller/command";
  std::string mocap_topic = "/mocap/robot/pose";  ///< the root's pose (geometry_msgs/PoseStamped)
  std::string box_topic = "/mocap/box/pose";      ///< the task object's pose, if it has one
  /// Goals (geometry_msgs/PoseStamped in world_frame, RViz's "2D Nav Goal"): walk to its x, y and
  /// stand there (GoalSequence::Navigate).
  std::string goal_topic = "/move_base_simple/goal";
  std::string tf_topic = "/tf";  ///< the estimated root pose: world_frame -> base_frame
  std::string world_frame = "world", base_frame = "base";
  std::string status_topic = "/wbmppi/status";  ///< diagnostic_msgs/DiagnosticArray
  /// Operator commands in (std_msgs/String: damp, stop or resume; wbmppi send --transport ros1).
  std::string command_topic = "/wbmppi/command";
  std::string plan_topic = "/wbmppi/plan";  ///< nav_msgs/Path: the nominal sample's root path
  /// visualization_msgs/MarkerArray: sampled root paths (the best highlighted)
  std::string samples_topic = "/wbmppi/samples";
  int samples_shown = 32;  ///< sampled paths in the MarkerArray (the best always among them)
  /// Validation bounds on both ends, as bridge.dds's.
  double kp_max = 500, kd_max = 50, tau_max = 400;
};

template <class V>
void Visit(V& v, Ros1Config& c) {
  v.Enum("profile", c.profile, Ros1ProfileNames());
  v.String("master_uri", c.master_uri);
  v.Double("master_timeout_s", c.master_timeout_s, 0.1, 3600.0);
  v.String("controller_node", c.controller_node);
  v.String("robot_node", c.robot_node);
  v.Int("queue_size", c.queue_size, 1, 10000);
  v.Bool("tcp_nodelay", c.tcp_nodelay);
  v.Ints("motor_slots", c.motor_slots, 0, kMaxJoints, 0, 19);
  v.Int("contact_threshold", c.contact_threshold, 0, 32767);
  v.String("low_state_topic", c.low_state_topic);
  v.String("low_cmd_topic", c.low_cmd_topic);
  v.String("joint_states_topic", c.joint_states_topic);
  v.String("imu_topic", c.imu_topic);
  v.String("commands_topic", c.commands_topic);
  v.String("mocap_topic", c.mocap_topic);
  v.String("box_topic", c.box_topic);
  v.String("goal_topic", c.goal_topic);
  v.String("tf_topic", c.tf_topic);
  v.String("world_frame", c.world_frame);
  v.String("base_frame", c.base_frame);
  v.String("status_topic", c.status_topic);
  v.String("command_topic", c.command_topic);
  v.String("plan_topic", c.plan_topic);
  v.String("samples_topic", c.samples_topic);
  v.Int("samples_shown", c.samples_shown, 0, 100000);
  v.Double("kp_max", c.kp_max, 0, 10000);
  v.Double("kd_max", c.kd_max, 0, 1000);
  v.Double("tau_max", c.tau_max, 0, 10000);
}

struct BridgeConfig {
  /// lcm: the Go1 driver's LCM messages (lcm/*.lcm) on `url`; dds: Unitree's DDS messages and
  /// ROS 2 messages (`dds`); ros1: the Go1's ROS 1 driver or ros_control over roscpp (`ros1`).
  TransportKind transport = TransportKind::kLcm;
  /// LCM URL. ttl=0 keeps multicast on this host.
  std::string url = "udpm://239.255.76.67:7667?ttl=0";
  /// Simulated robot only (a real robot never waits): the robot steps when the controller's
  /// targets for its last state have arrived, and the controller answers every state at once,
  /// planning inline every 1/planner.rate_hz of robot time. Closed-loop results then do not depend
  /// on the machine's speed or load (tests). Both nodes must agree.
  bool lock_step = false;
  DdsConfig dds;
  Ros1Config ros1;
  RobotNodeConfig robot;
  ControllerNodeConfig controller;
  SafetyConfig safety;
};

/// Throws ConfigError unless url is an LCM URL this bridge supports (udpm://, memq://, file://).
void CheckBridgeUrl(const std::string& url);

template <class V>
void Visit(V& v, BridgeConfig& c) {
  v.Enum("transport", c.transport, TransportKindNames());
  v.String("url", c.url);
  v.Bool("lock_step", c.lock_step);
  v.Struct("dds", c.dds);
  v.Struct("ros1", c.ros1);
  v.Struct("robot", c.robot);
  v.Struct("controller", c.controller);
  v.Struct("safety", c.safety);
}

}  // namespace wbmppi
