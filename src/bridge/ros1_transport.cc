#include "wbmppi/bridge/ros1_transport.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Path.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>
#include <unitree_legged_msgs/LowCmd.h>
#include <unitree_legged_msgs/LowState.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <array>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "joint_bounds.h"
#include "ros1_node.h"
#include "status_fields.h"
#include "wbmppi/bridge/messages.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/config/io_error.h"

namespace wbmppi {

namespace {

using ros1::CheckTopic;
using unitree_legged_msgs::LowCmd;
using unitree_legged_msgs::LowState;

constexpr int kSlots = 20;             // LowCmd.motorCmd, LowState.motorState
constexpr float kPosStop = 2.146e9f;   // unitree_legged_sdk's "no position target" (PosStopF)
constexpr float kVelStop = 16000.0f;   // and "no velocity target" (VelStopF)
constexpr std::uint8_t kServo = 0x0A;  // the Go1's motor mode: servo (PMSM)
constexpr char kStampLabel[] = "stamp_us=";
// What the simulated robot sent with a state, before it and stamped alike (LowState.reserve).
constexpr std::uint32_t kWithMocap = 1, kWithImu = 2;

bool Legged(const Ros1Config& c) { return c.profile == Ros1Profile::kUnitreeLegged; }

// Validates the config against the model before anything reaches the network: topics, and for
// unitree_legged the actuator -> slot map.
std::array<int, kMaxJoints> CheckConfig(const Ros1Config& c, const mjModel* m) {
  for (const auto& [topic, field] : {std::pair{&c.low_state_topic, "low_state_topic"},
                                     {&c.low_cmd_topic, "low_cmd_topic"},
                                     {&c.joint_states_topic, "joint_states_topic"},
                                     {&c.imu_topic, "imu_topic"},
                                     {&c.commands_topic, "commands_topic"},
                                     {&c.mocap_topic, "mocap_topic"},
                                     {&c.box_topic, "box_topic"},
                                     {&c.goal_topic, "goal_topic"},
                                     {&c.tf_topic, "tf_topic"},
                                     {&c.status_topic, "status_topic"},
                                     {&c.plan_topic, "plan_topic"},
                                     {&c.samples_topic, "samples_topic"}})
    CheckTopic(*topic, field);
  std::array<int, kMaxJoints> slot{};
  if (!Legged(c)) return slot;
  if (m->nu > kSlots)
    throw ConfigError("field 'bridge.ros1.profile': unitree_legged carries " +
                      std::to_string(kSlots) + " motors; the model has " + std::to_string(m->nu) +
                      " actuators");
  if (!c.motor_slots.empty() && static_cast<int>(c.motor_slots.size()) != m->nu)
    throw ConfigError("field 'bridge.ros1.motor_slots': " + std::to_string(c.motor_slots.size()) +
                      " entries; the model has " + std::to_string(m->nu) +
                      " actuators (one slot each, or none for slot i = actuator i)");
  std::array<bool, kSlots> used{};
  for (int i = 0; i < m->nu; ++i) {
    const int s = c.motor_slots.empty() ? i : c.motor_slots[i];
    if (used[s])
      throw ConfigError("field 'bridge.ros1.motor_slots[" + std::to_string(i) + "]': slot " +
                        std::to_string(s) + " is used twice");
    used[s] = true;
    slot[i] = s;
  }
  return slot;
}

std::uint32_t TickOf(std::int64_t stamp_us) {
  return static_cast<std::uint32_t>((stamp_us + 500) / 1000);
}
ros::Time TimeOf(std::int64_t stamp_us) {
  return ros::Time(static_cast<std::uint32_t>(stamp_us / 1000000),
                   static_cast<std::uint32_t>((stamp_us % 1000000) * 1000));
}
std::int64_t StampOf(const ros::Time& t) {
  return std::int64_t(t.sec) * 1000000 + std::int64_t(t.nsec / 1000);
}

// nullptr for a valid pose (position within position_max, a unit quaternion), else the field.
const char* CheckPose(const geometry_msgs::PoseStamped& m, const MessageLimits& l) {
  const auto& p = m.pose.position;
  const auto& o = m.pose.orientation;
  const double pos[3] = {p.x, p.y, p.z}, q[4] = {o.w, o.x, o.y, o.z};
  if (!AllWithin(pos, 3, -l.position_max, l.position_max)) return "pose.position";
  if (!UnitQuat(q, l.quat_norm_tolerance)) return "pose.orientation";
  return nullptr;
}

// The status as a DiagnosticArray (one status, the fields as key/values) and back.
diagnostic_msgs::DiagnosticArray StatusMessage(const ControllerStatus& s) {
  diagnostic_msgs::DiagnosticStatus st;
  st.level = s.mode == 0 ? 0 : (s.mode == 1 ? 1 : 2);  // running OK, damping WARN, else ERROR
  st.name = "wbmppi/controller";
  st.message = s.reason;
  st.hardware_id = "wbmppi";
  for (const auto& [key, value] : StatusFields(s)) {
    diagnostic_msgs::KeyValue k;
    k.key = key;
    k.value = value;
    st.values.push_back(k);
  }
  diagnostic_msgs::DiagnosticArray a;
  a.header.stamp = ros::Time::now();
  a.status.push_back(st);
  return a;
}
bool ReadStatus(const diagnostic_msgs::DiagnosticArray& m, ControllerStatus* s) {
  StatusFieldReader reader(s);
  if (m.status.empty()) return false;
  s->reason = m.status[0].message;
  for (const auto& k : m.status[0].values) reader.Field(k.key, k.value.c_str());
  reader.Finish();
  return true;
}

// One controller at a time: a command from another node is refused while the first is alive (it
// has sent within the last half second of wall time).
class OnePublisher {
 public:
  bool Refuses(const std::string& name) const {
    return !name_.empty() && name != name_ && (ros::WallTime::now() - seen_).toSec() < 0.5;
  }
  void Accepted(const std::string& name) {
    name_ = name;
    seen_ = ros::WallTime::now();
  }

 private:
  std::string name_;
  ros::WallTime seen_;
};

// --- the controller's end -------------------------------------------------------------------

class ControllerEnd final : public ControllerTransport {
 public:
  ControllerEnd(const Ros1Config& c, bool lock_step, const mjModel* m)
      : c_(c),
        lock_step_(lock_step),
        slot_(CheckConfig(c, m)),
        bounds_(BoundsOf(m, c.kp_max, c.kd_max, c.tau_max)),
        names_(Legged(c) ? std::vector<std::string>() : JointNames(m, "bridge.ros1.profile")),
        node_(c, c.controller_node) {
    ros::NodeHandle& nh = node_.handle();
    const int q = node_.queue_size();
    if (Legged(c)) {
      state_sub_ =
          nh.subscribe(c.low_state_topic, q, &ControllerEnd::OnLowState, this, node_.hints());
      cmd_pub_ = nh.advertise<LowCmd>(c.low_cmd_topic, q);
    } else {
      joints_sub_ =
          nh.subscribe(c.joint_states_topic, q, &ControllerEnd::OnJointState, this, node_.hints());
      imu_sub_ = nh.subscribe(c.imu_topic, q, &ControllerEnd::OnImuMessage, this, node_.hints());
      cmd_pub_ = nh.advertise<std_msgs::Float64MultiArray>(c.commands_topic, q);
      index_.fill(-1);
      command_.layout.dim.resize(1);
      command_.data.resize(bounds_.joints);
    }
    box_sub_ = nh.subscribe(c.box_topic, q, &ControllerEnd::OnBox, this, node_.hints());
    pose_sub_ = nh.subscribe(c.mocap_topic, q, &ControllerEnd::OnPose, this, node_.hints());
    goal_sub_ = nh.subscribe(c.goal_topic, q, &ControllerEnd::OnGoalPose, this, node_.hints());
    command_sub_ = nh.subscribe(c.command_topic, q, &ControllerEnd::OnCommand, this, node_.hints());
    status_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>(c.status_topic, q);
    tf_pub_ = nh.advertise<tf2_msgs::TFMessage>(c.tf_topic, q);
    plan_pub_ = nh.advertise<nav_msgs::Path>(c.plan_topic, 1);
    samples_pub_ = nh.advertise<visualization_msgs::MarkerArray>(c.samples_topic, 1);
    // The command's constant parts.
    low_cmd_.head = {0xFE, 0xEF};
    low_cmd_.levelFlag = 0xFF;  // low-level control
  }

  void SendTargets(const PdCommand& command, std::int64_t stamp_us, std::int64_t) override {
    if (!Legged(c_)) {
      std::copy(command.q_des.begin(), command.q_des.begin() + bounds_.joints,
                command_.data.begin());
      char label[40];
      std::snprintf(label, sizeof(label), "%s%" PRId64, kStampLabel, stamp_us);
      command_.layout.dim[0].label = label;
      command_.layout.dim[0].size = command_.layout.dim[0].stride = bounds_.joints;
      return cmd_pub_.publish(command_);
    }
    for (auto& mc : low_cmd_.motorCmd) {
      mc.mode = 0;
      mc.q = kPosStop;
      mc.dq = kVelStop;
      mc.tau = mc.Kp = mc.Kd = 0;
    }
    for (int i = 0; i < bounds_.joints; ++i) {
      auto& mc = low_cmd_.motorCmd[slot_[i]];
      mc.mode = kServo;
      mc.q = static_cast<float>(command.q_des[i]);
      mc.dq = static_cast<float>(command.qd_des[i]);
      mc.tau = static_cast<float>(command.tau_ff[i]);
      mc.Kp = static_cast<float>(command.kp[i]);
      mc.Kd = static_cast<float>(command.kd[i]);
    }
    low_cmd_.reserve = TickOf(stamp_us);
    cmd_pub_.publish(low_cmd_);
  }

  void SendStatus(const ControllerStatus& s) override { status_pub_.publish(StatusMessage(s)); }

  void SendEstimate(const double* p, const double* q, std::int64_t) override {
    tf_.transforms.resize(1);
    geometry_msgs::TransformStamped& t = tf_.transforms[0];
    t.header.stamp = ros::Time::now();
    t.header.frame_id = c_.world_frame;
    t.child_frame_id = c_.base_frame;
    t.transform.translation.x = p[0];
    t.transform.translation.y = p[1];
    t.transform.translation.z = p[2];
    t.transform.rotation.w = q[0];
    t.transform.rotation.x = q[1];
    t.transform.rotation.y = q[2];
    t.transform.rotation.z = q[3];
    tf_pub_.publish(tf_);
  }

  bool WantsPlans() const override { return true; }

  // Sample 0 (the nominal) as the path; samples_shown sampled paths as line strips, spread over
  // the samples, the best one highlighted in its own namespace.
  void SendPlan(const RootPaths& r, std::int64_t) override {
    if (r.samples <= 0) return;
    const ros::Time now = ros::Time::now();
    path_.header.stamp = now;
    path_.header.frame_id = c_.world_frame;
    path_.poses.resize(r.points);
    for (int i = 0; i < r.points; ++i) {
      geometry_msgs::PoseStamped& ps = path_.poses[i];
      ps.header.stamp = now + ros::Duration(i * r.stride * r.dt);
      ps.header.frame_id = c_.world_frame;
      ps.pose.position.x = r.path(0)[3 * i];
      ps.pose.position.y = r.path(0)[3 * i + 1];
      ps.pose.position.z = r.path(0)[3 * i + 2];
      ps.pose.orientation.w = 1;
    }
    plan_pub_.publish(path_);
    const int shown = std::min(c_.samples_shown, r.samples);
    markers_.markers.resize(shown + (r.best >= 0 ? 1 : 0));
    for (int k = 0; k < static_cast<int>(markers_.markers.size()); ++k) {
      const bool best = k == shown;
      const int n = best ? r.best : static_cast<int>(static_cast<long>(k) * r.samples / shown);
      visualization_msgs::Marker& mk = markers_.markers[k];
      mk.header.stamp = now;
      mk.header.frame_id = c_.world_frame;
      mk.ns = best ? "best" : "samples";
      mk.id = best ? 0 : k;
      mk.type = visualization_msgs::Marker::LINE_STRIP;
      mk.action = visualization_msgs::Marker::ADD;
      mk.pose.orientation.w = 1;
      mk.scale.x = best ? 0.02 : 0.005;  // line width [m]
      mk.color.r = best ? 0.1f : 0.6f;
      mk.color.g = best ? 0.9f : 0.6f;
      mk.color.b = best ? 0.2f : 0.9f;
      mk.color.a = best ? 1.0f : 0.4f;
      mk.points.resize(r.points);
      for (int i = 0; i < r.points; ++i) {
        mk.points[i].x = r.path(n)[3 * i];
        mk.points[i].y = r.path(n)[3 * i + 1];
        mk.points[i].z = r.path(n)[3 * i + 2];
      }
    }
    samples_pub_.publish(markers_);
  }

  int Poll(double timeout_s, ControllerEvents& events) override {
    events_ = &events;
    handled_ = 0;
    node_.Poll(timeout_s);
    events_ = nullptr;
    return handled_;
  }

 private:
  void Reject(StateChannel channel, const std::string& field) {
    error_ = field;
    events_->OnRejected(channel, error_.c_str());
  }

  // Lock step: ROS 1 carries each topic on its own connection, so a state may overtake the
  // mocap pose (or, on ros_control, the IMU) that the simulated robot sent before it with the
  // same stamp. Such a state is held until they have come (what it was sent with: `kWith*` bits
  // in LowState.reserve / names in JointState.header.frame_id); a newer state releases it as is.
  void OnLowState(const LowState::ConstPtr& msg) {
    ++handled_;
    Hold(std::int64_t(msg->tick) * 1000, msg->reserve, msg, nullptr);
  }
  void OnJointState(const sensor_msgs::JointState::ConstPtr& msg) {
    ++handled_;
    const std::string& f = msg->header.frame_id;
    const std::uint32_t with = (f.find("mocap") != std::string::npos ? kWithMocap : 0u) |
                               (f.find("imu") != std::string::npos ? kWithImu : 0u);
    Hold(StampOf(msg->header.stamp), with, nullptr, msg);
  }
  void Hold(std::int64_t stamp_us, std::uint32_t with, const LowState::ConstPtr& legged,
            const sensor_msgs::JointState::ConstPtr& joints) {
    if (held_.active && held_.stamp_us != stamp_us) Release();
    held_ = {true, stamp_us, with, legged, joints};
    if (!lock_step_ || Complete()) Release();
  }
  bool Complete() const {
    return (!(held_.with & kWithMocap) || mocap_us_ >= held_.stamp_us) &&
           (!(held_.with & kWithImu) || imu_us_ >= held_.stamp_us);
  }
  void Release() {
    if (!held_.active) return;
    held_.active = false;
    if (held_.legged) DeliverLegged(*held_.legged);
    if (held_.joints) DeliverJoints(*held_.joints);
    held_.legged.reset();
    held_.joints.reset();
  }
  void Arrived(std::int64_t* seen_us, std::int64_t stamp_us) {
    *seen_us = std::max(*seen_us, stamp_us);
    if (held_.active && Complete()) Release();
  }

  // IMU first (the joints complete a state, as leg_control_data does over LCM).
  void DeliverLegged(const LowState& m) {
    const std::int64_t stamp_us = std::int64_t(m.tick) * 1000;
    const MessageLimits& l = bounds_.limits;
    const auto& imu = m.imu;
    if (!UnitQuat(imu.quaternion.data(), l.quat_norm_tolerance)) {
      Reject(StateChannel::kImu, "low_state.imu.quaternion");
    } else if (!AllWithin(imu.gyroscope.data(), 3, -l.omega_max, l.omega_max)) {
      Reject(StateChannel::kImu, "low_state.imu.gyroscope");
    } else if (!AllWithin(imu.accelerometer.data(), 3, -l.accel_max, l.accel_max)) {
      Reject(StateChannel::kImu, "low_state.imu.accelerometer");
    } else {
      for (int k = 0; k < 3; ++k) {
        part_.gyro[k] = imu.gyroscope[k];
        part_.accel[k] = imu.accelerometer[k];
      }
      for (int k = 0; k < 4 && k < kMaxFeet; ++k)
        part_.contact[k] = m.footForce[k] > c_.contact_threshold;
      events_->OnImu(part_, stamp_us);
    }
    for (int i = 0; i < bounds_.joints; ++i) {
      const auto& ms = m.motorState[slot_[i]];
      const char* bad = !Within(ms.q, bounds_.q_lo[i], bounds_.q_hi[i]) ? "low_state.motorState.q"
                        : !Within(ms.dq, -l.qd_max, l.qd_max)           ? "low_state.motorState.dq"
                        : !Within(ms.tauEst, -l.tau_max, l.tau_max) ? "low_state.motorState.tauEst"
                                                                    : nullptr;
      if (bad) return Reject(StateChannel::kJoints, bad);
      part_.q[i] = ms.q;
      part_.qd[i] = ms.dq;
    }
    part_.time = std::int64_t(m.tick) * 1e-3;
    events_->OnJoints(part_, stamp_us);
  }

  void DeliverJoints(const sensor_msgs::JointState& m) {
    const MessageLimits& l = bounds_.limits;
    const std::size_t count = m.name.size();
    if (m.position.size() != count || m.velocity.size() != count)
      return Reject(StateChannel::kJoints,
                    "joint_states (position and velocity must have one value per name)");
    for (int i = 0; i < bounds_.joints; ++i) {
      // The index found last time, else a search by name (a driver may order joints its way).
      int k = index_[i];
      if (k < 0 || k >= static_cast<int>(count) || m.name[k] != names_[i]) {
        const auto it = std::find(m.name.begin(), m.name.end(), names_[i]);
        k = index_[i] = it == m.name.end() ? -1 : static_cast<int>(it - m.name.begin());
      }
      if (k < 0) return Reject(StateChannel::kJoints, "joint_states.name (a joint is missing)");
      if (!Within(m.position[k], bounds_.q_lo[i], bounds_.q_hi[i]))
        return Reject(StateChannel::kJoints, "joint_states.position");
      if (!Within(m.velocity[k], -l.qd_max, l.qd_max))
        return Reject(StateChannel::kJoints, "joint_states.velocity");
      part_.q[i] = m.position[k];
      part_.qd[i] = m.velocity[k];
    }
    const std::int64_t stamp_us = StampOf(m.header.stamp);
    part_.time = static_cast<double>(stamp_us) * 1e-6;
    events_->OnJoints(part_, stamp_us);
  }

  void OnImuMessage(const sensor_msgs::Imu::ConstPtr& msg) {
    ++handled_;
    const sensor_msgs::Imu& m = *msg;
    const MessageLimits& l = bounds_.limits;
    const double q[4] = {m.orientation.w, m.orientation.x, m.orientation.y, m.orientation.z};
    const double w[3] = {m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z};
    const double a[3] = {m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z};
    if (!UnitQuat(q, l.quat_norm_tolerance)) return Reject(StateChannel::kImu, "imu.orientation");
    if (!AllWithin(w, 3, -l.omega_max, l.omega_max))
      return Reject(StateChannel::kImu, "imu.angular_velocity");
    if (!AllWithin(a, 3, -l.accel_max, l.accel_max))
      return Reject(StateChannel::kImu, "imu.linear_acceleration");
    for (int k = 0; k < 3; ++k) {
      part_.gyro[k] = w[k];
      part_.accel[k] = a[k];
    }
    part_.contact.fill(false);  // ros_control reports no foot contact
    events_->OnImu(part_, StampOf(m.header.stamp));
    Arrived(&imu_us_, StampOf(m.header.stamp));
  }

  // The box's pose is kept and delivered with the next robot pose, as over LCM and DDS.
  void OnBox(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    ++handled_;
    if (const char* bad = CheckPose(*msg, bounds_.limits))
      return Reject(StateChannel::kMocap, std::string("box.") + bad);
    const auto& p = msg->pose.position;
    box_ = {p.x, p.y, p.z};
    have_box_ = true;
  }

  void OnPose(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    ++handled_;
    if (const char* bad = CheckPose(*msg, bounds_.limits))
      return Reject(StateChannel::kMocap, std::string("mocap.") + bad);
    const auto& p = msg->pose.position;
    const auto& o = msg->pose.orientation;
    part_.mocap = true;
    part_.mocap_position = {p.x, p.y, p.z};
    part_.mocap_quat = {o.w, o.x, o.y, o.z};
    if (have_box_) part_.box_position = box_;
    events_->OnMocap(part_, have_box_, StampOf(msg->header.stamp));
    have_box_ = false;
    Arrived(&mocap_us_, StampOf(msg->header.stamp));
  }

  void OnGoalPose(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    ++handled_;
    if (const char* bad = CheckPose(*msg, bounds_.limits))
      return Reject(StateChannel::kOperator, std::string("goal.") + bad);
    if (!msg->header.frame_id.empty() && msg->header.frame_id != c_.world_frame)
      return Reject(StateChannel::kOperator, "goal.header.frame_id (not the world frame)");
    events_->OnGoal(msg->pose.position.x, msg->pose.position.y);
  }

  void OnCommand(const std_msgs::String::ConstPtr& msg) {
    ++handled_;
    OperatorCommand command;
    if (!ParseOperatorCommand(msg->data, &command))
      return Reject(StateChannel::kOperator, "command.data (not one of damp, stop, resume)");
    events_->OnOperator(command);
  }

  Ros1Config c_;
  bool lock_step_;
  std::array<int, kMaxJoints> slot_;
  JointBounds bounds_;
  std::vector<std::string> names_;  // ros_control: the model's joint names, in actuator order
  struct Held {
    bool active = false;
    std::int64_t stamp_us = 0;
    std::uint32_t with = 0;
    LowState::ConstPtr legged;
    sensor_msgs::JointState::ConstPtr joints;
  } held_;
  std::int64_t mocap_us_ = -1, imu_us_ = -1;  // the newest valid pose's and IMU's stamps
  ros1::Node node_;
  ros::Subscriber state_sub_, joints_sub_, imu_sub_, box_sub_, pose_sub_, goal_sub_, command_sub_;
  ros::Publisher cmd_pub_, status_pub_, tf_pub_, plan_pub_, samples_pub_;
  LowCmd low_cmd_;
  std_msgs::Float64MultiArray command_;
  tf2_msgs::TFMessage tf_;
  nav_msgs::Path path_;
  visualization_msgs::MarkerArray markers_;
  std::array<int, kMaxJoints> index_{};  // ros_control: each joint's index in the last JointState
  ControllerEvents* events_ = nullptr;   // during Poll
  int handled_ = 0;
  SensorSample part_;
  std::array<double, 3> box_{};
  bool have_box_ = false;
  std::string error_;
};

// --- the robot's end ------------------------------------------------------------------------

class RobotEnd final : public RobotTransport {
 public:
  RobotEnd(const Ros1Config& c, const mjModel* m)
      : c_(c),
        slot_(CheckConfig(c, m)),
        bounds_(BoundsOf(m, c.kp_max, c.kd_max, c.tau_max)),
        names_(Legged(c) ? std::vector<std::string>() : JointNames(m, "bridge.ros1.profile")),
        gains_(Legged(c) ? ServoGains() : ServoGainsOf(m, names_, "bridge.ros1.profile")),
        node_(c, c.robot_node) {
    ros::NodeHandle& nh = node_.handle();
    const int q = node_.queue_size();
    if (Legged(c)) {
      state_pub_ = nh.advertise<LowState>(c.low_state_topic, q);
      cmd_sub_ = nh.subscribe<LowCmd>(
          c.low_cmd_topic, q,
          boost::function<void(const ros::MessageEvent<const LowCmd>&)>(
              [this](const ros::MessageEvent<const LowCmd>& e) { OnLowCmd(e); }),
          ros::VoidConstPtr(), node_.hints());
      state_.head = {0xFE, 0xEF};
      state_.levelFlag = 0xFF;
    } else {
      joints_pub_ = nh.advertise<sensor_msgs::JointState>(c.joint_states_topic, q);
      imu_pub_ = nh.advertise<sensor_msgs::Imu>(c.imu_topic, q);
      cmd_sub_ = nh.subscribe<std_msgs::Float64MultiArray>(
          c.commands_topic, q,
          boost::function<void(const ros::MessageEvent<const std_msgs::Float64MultiArray>&)>(
              [this](const ros::MessageEvent<const std_msgs::Float64MultiArray>& e) {
                OnCommands(e);
              }),
          ros::VoidConstPtr(), node_.hints());
      joints_.name = names_;
      joints_.position.resize(bounds_.joints);
      joints_.velocity.resize(bounds_.joints);
      joints_.effort.resize(bounds_.joints);
    }
    box_pub_ = nh.advertise<geometry_msgs::PoseStamped>(c.box_topic, q);
    pose_pub_ = nh.advertise<geometry_msgs::PoseStamped>(c.mocap_topic, q);
    status_sub_ = nh.subscribe(c.status_topic, q, &RobotEnd::OnStatusMessage, this, node_.hints());
  }

  void SendImu(const SensorSample& s, const double* imu_quat, std::int64_t) override {
    if (!Legged(c_)) {
      imu_sent_us_ = ToMicros(s.time);
      imu_.header.stamp = TimeOf(imu_sent_us_);
      imu_.header.frame_id = "imu";
      imu_.orientation.w = imu_quat[0];
      imu_.orientation.x = imu_quat[1];
      imu_.orientation.y = imu_quat[2];
      imu_.orientation.z = imu_quat[3];
      imu_.angular_velocity.x = s.gyro[0];
      imu_.angular_velocity.y = s.gyro[1];
      imu_.angular_velocity.z = s.gyro[2];
      imu_.linear_acceleration.x = s.accel[0];
      imu_.linear_acceleration.y = s.accel[1];
      imu_.linear_acceleration.z = s.accel[2];
      return imu_pub_.publish(imu_);
    }
    auto& imu = state_.imu;
    for (int k = 0; k < 4; ++k) imu.quaternion[k] = static_cast<float>(imu_quat[k]);
    for (int k = 0; k < 3; ++k) {
      imu.gyroscope[k] = static_cast<float>(s.gyro[k]);
      imu.accelerometer[k] = static_cast<float>(s.accel[k]);
    }
    RollPitchYaw(imu_quat, imu.rpy.data());
    for (int k = 0; k < 4 && k < kMaxFeet; ++k) state_.footForce[k] = s.contact[k] ? 100 : 0;
  }

  // unitree_legged: one LowState per state, the encoders with the IMU of the last SendImu.
  void SendJoints(const SensorSample& s, const double* tau_est, std::int64_t) override {
    const std::int64_t stamp_us = ToMicros(s.time);
    last_state_us_ = stamp_us;
    if (!Legged(c_)) {
      joints_.header.stamp = TimeOf(stamp_us);
      joints_.header.frame_id = imu_sent_us_ == stamp_us ? "imu" : "";
      if (mocap_sent_us_ == stamp_us) joints_.header.frame_id += "+mocap";
      for (int i = 0; i < bounds_.joints; ++i) {
        joints_.position[i] = s.q[i];
        joints_.velocity[i] = s.qd[i];
        joints_.effort[i] = tau_est[i];
      }
      return joints_pub_.publish(joints_);
    }
    for (int i = 0; i < bounds_.joints; ++i) {
      auto& ms = state_.motorState[slot_[i]];
      ms.mode = kServo;
      ms.q = static_cast<float>(s.q[i]);
      ms.dq = static_cast<float>(s.qd[i]);
      ms.tauEst = static_cast<float>(tau_est[i]);
    }
    state_.tick = TickOf(stamp_us);
    state_.reserve = mocap_sent_us_ == stamp_us ? kWithMocap : 0u;
    ticks_[next_tick_++ % ticks_.size()] = {state_.tick, stamp_us};
    state_pub_.publish(state_);
  }

  // The box's pose first, then the robot's (the controller pairs them in that order).
  void SendMocap(const SensorSample& s, bool box_valid) override {
    mocap_sent_us_ = ToMicros(s.time);
    geometry_msgs::PoseStamped m;
    m.header.stamp = TimeOf(mocap_sent_us_);
    m.header.frame_id = c_.world_frame;
    if (box_valid) {
      m.pose.position.x = s.box_position[0];
      m.pose.position.y = s.box_position[1];
      m.pose.position.z = s.box_position[2];
      m.pose.orientation.w = 1;
      box_pub_.publish(m);
    }
    m.pose.position.x = s.mocap_position[0];
    m.pose.position.y = s.mocap_position[1];
    m.pose.position.z = s.mocap_position[2];
    m.pose.orientation.w = s.mocap_quat[0];
    m.pose.orientation.x = s.mocap_quat[1];
    m.pose.orientation.y = s.mocap_quat[2];
    m.pose.orientation.z = s.mocap_quat[3];
    pose_pub_.publish(m);
  }

  int Poll(double timeout_s, RobotEvents& events) override {
    events_ = &events;
    handled_ = 0;
    node_.Poll(timeout_s);
    events_ = nullptr;
    return handled_;
  }

 private:
  void Rejected(const std::string& field) {
    error_ = field;
    events_->OnTargetsRejected(error_.c_str());
  }

  void OnLowCmd(const ros::MessageEvent<const LowCmd>& e) {
    ++handled_;
    if (publisher_.Refuses(e.getPublisherName()))
      return events_->OnTargetsRejected("low_cmd: a second publisher");
    const LowCmd& m = *e.getConstMessage();
    if (m.head[0] != 0xFE || m.head[1] != 0xEF) return Rejected("low_cmd.head");
    if (m.levelFlag != 0xFF) return Rejected("low_cmd.levelFlag");
    const MessageLimits& l = bounds_.limits;
    PdCommand c;
    for (int i = 0; i < bounds_.joints; ++i) {
      const auto& mc = m.motorCmd[slot_[i]];
      if (mc.mode == 0) continue;  // motor off: no torque
      // A stiff target may lie outside the joint range by what the controller's torque limit
      // makes of it while the joint moves fast (tau_max / Kp), as on the DDS profiles; with Kp 0
      // (damping) q pulls at nothing and only has to be finite.
      const double slack = mc.Kp > 0 ? l.tau_max / mc.Kp : 1e30;
      const char* bad = mc.mode != kServo                                                 ? "mode"
                        : !Within(mc.Kp, 0.0, l.kp_max)                                   ? "Kp"
                        : !Within(mc.Kd, 0.0, l.kd_max)                                   ? "Kd"
                        : !std::isfinite(mc.q)                                            ? "q"
                        : !Within(mc.q, bounds_.q_lo[i] - slack, bounds_.q_hi[i] + slack) ? "q"
                        : !Within(mc.dq, -l.qd_max, l.qd_max)                             ? "dq"
                        : !Within(mc.tau, -l.tau_max, l.tau_max)                          ? "tau"
                                                                                          : nullptr;
      if (bad) return Rejected(std::string("low_cmd.motorCmd.") + bad);
      c.q_des[i] = mc.q;
      c.qd_des[i] = mc.dq;
      c.tau_ff[i] = mc.tau;
      c.kp[i] = mc.Kp;
      c.kd[i] = mc.Kd;
    }
    publisher_.Accepted(e.getPublisherName());
    std::int64_t stamp_us = std::int64_t(m.reserve) * 1000;
    for (const auto& [t, us] : ticks_)
      if (t == m.reserve && us >= 0) stamp_us = us;
    events_->OnTargets(c, stamp_us);
  }

  void OnCommands(const ros::MessageEvent<const std_msgs::Float64MultiArray>& e) {
    ++handled_;
    if (publisher_.Refuses(e.getPublisherName()))
      return events_->OnTargetsRejected("commands: a second publisher");
    const std_msgs::Float64MultiArray& m = *e.getConstMessage();
    if (m.data.size() != static_cast<std::size_t>(bounds_.joints) || m.layout.data_offset != 0)
      return events_->OnTargetsRejected("commands.data (one target per joint, no offset)");
    PdCommand c;
    for (int i = 0; i < bounds_.joints; ++i) {
      const double slack = gains_.kp[i] > 0 ? bounds_.limits.tau_max / gains_.kp[i] : 0.0;
      if (!Within(m.data[i], bounds_.q_lo[i] - slack, bounds_.q_hi[i] + slack))
        return events_->OnTargetsRejected("commands.data");
      c.q_des[i] = m.data[i];
      c.kp[i] = gains_.kp[i];
      c.kd[i] = gains_.kd[i];
    }
    publisher_.Accepted(e.getPublisherName());
    // The answered state's stamp, if the sender put it in the layout; else the last state's.
    std::int64_t stamp_us = last_state_us_;
    if (!m.layout.dim.empty() && m.layout.dim[0].label.rfind(kStampLabel, 0) == 0)
      stamp_us = std::strtoll(m.layout.dim[0].label.c_str() + sizeof(kStampLabel) - 1, nullptr, 10);
    events_->OnTargets(c, stamp_us);
  }

  void OnStatusMessage(const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
    ++handled_;
    ControllerStatus s;
    if (ReadStatus(*msg, &s)) events_->OnStatus(s);
  }

  Ros1Config c_;
  std::array<int, kMaxJoints> slot_;
  JointBounds bounds_;
  std::vector<std::string> names_;
  ServoGains gains_;  // ros_control: the robot's own servo gains
  ros1::Node node_;
  ros::Publisher state_pub_, joints_pub_, imu_pub_, box_pub_, pose_pub_;
  ros::Subscriber cmd_sub_, status_sub_;
  LowState state_;
  sensor_msgs::JointState joints_;
  sensor_msgs::Imu imu_;
  std::array<std::pair<std::uint32_t, std::int64_t>, 16> ticks_{};  // recent (tick, stamp_us)
  std::size_t next_tick_ = 0;
  std::int64_t last_state_us_ = 0;
  std::int64_t mocap_sent_us_ = -1, imu_sent_us_ = -1;  // stamps of the last SendMocap / SendImu
  OnePublisher publisher_;
  RobotEvents* events_ = nullptr;  // during Poll
  int handled_ = 0;
  std::string error_;
};

}  // namespace

bool HaveRos1() { return true; }

void SendRos1OperatorCommand(const Ros1Config& c, OperatorCommand command, double timeout_s) {
  CheckTopic(c.command_topic, "command_topic");
  Ros1Config own = c;
  own.master_timeout_s = timeout_s;
  ros1::Node node(own, "wbmppi_send");
  ros::Publisher pub = node.handle().advertise<std_msgs::String>(c.command_topic, 1);
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (pub.getNumSubscribers() == 0) {
    if (ros::WallTime::now() > end)
      throw IoError("ROS 1: no controller subscribes to " + c.command_topic + " within " +
                    std::to_string(timeout_s) + " s");
    ros::WallDuration(0.02).sleep();
  }
  std_msgs::String m;
  m.data = OperatorCommandName(command);
  pub.publish(m);
  ros::WallDuration(0.2).sleep();  // roscpp sends from its own thread: let it go out
}

std::unique_ptr<ControllerTransport> MakeRos1ControllerTransport(const BridgeConfig& config,
                                                                 const mjModel* model) {
  return std::make_unique<ControllerEnd>(config.ros1, config.lock_step, model);
}

std::unique_ptr<RobotTransport> MakeRos1RobotTransport(const BridgeConfig& config,
                                                       const mjModel* model) {
  return std::make_unique<RobotEnd>(config.ros1, model);
}

}  // namespace wbmppi
