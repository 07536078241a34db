#include "ros2_control_transport.h"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "dds_endpoints.h"
#include "ros2_msgs.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/robot/robot_description.h"

namespace wbmppi {

namespace {

using namespace dds;  // NOLINT: the shared DDS pieces (dds_endpoints.h)

constexpr char kStampLabel[] = "stamp_us=";

void CheckTopics(const DdsConfig& c) {
  CheckTopic(c.joint_states_topic, "joint_states_topic");
  CheckTopic(c.imu_topic, "imu_topic");
  CheckTopic(c.commands_topic, "commands_topic");
  CheckTopic(c.mocap_topic, "mocap_topic");
  CheckTopic(c.box_topic, "box_topic");
  CheckTopic(c.status_topic, "status_topic");
  CheckTopic(c.tf_topic, "tf_topic");
  CheckTopic(c.goal_topic, "goal_topic");
  CheckTopic(c.plan_topic, "plan_topic");
  CheckTopic(c.command_topic, "command_topic");
}

std::vector<std::string> JointNames(const mjModel* m) {
  return wbmppi::JointNames(m, "bridge.dds.profile");
}

// --- the controller's end -------------------------------------------------------------------

class ControllerEnd final : public ControllerTransport {
 public:
  ControllerEnd(const DdsConfig& c, const mjModel* m)
      : names_((CheckTopics(c), JointNames(m))),
        bounds_(BoundsOf(c, m)),
        dds_(c),
        mocap_(dds_, c),
        tf_(dds_, c),
        path_(dds_, c),
        operator_(dds_, c) {
    joints_reader_ =
        dds_.Reader(dds_.Topic(&sensor_msgs_msg_dds__JointState__desc, c.joint_states_topic));
    imu_reader_ = dds_.Reader(dds_.Topic(&sensor_msgs_msg_dds__Imu__desc, c.imu_topic));
    cmd_writer_ =
        dds_.Writer(dds_.Topic(&std_msgs_msg_dds__Float64MultiArray__desc, c.commands_topic));
    status_writer_ =
        dds_.Writer(dds_.Topic(&diagnostic_msgs_msg_dds__DiagnosticArray__desc, c.status_topic));
    index_.fill(-1);
  }

  void SendTargets(const PdCommand& command, std::int64_t stamp_us, std::int64_t) override {
    const int n = bounds_.joints;
    std::copy(command.q_des.begin(), command.q_des.begin() + n, data_.begin());
    std::snprintf(label_, sizeof(label_), "%s%" PRId64, kStampLabel, stamp_us);
    std_msgs_msg_dds__MultiArrayDimension_ dim{label_, static_cast<std::uint32_t>(n),
                                               static_cast<std::uint32_t>(n)};
    std_msgs_msg_dds__Float64MultiArray_ msg{};
    msg.layout.dim._maximum = msg.layout.dim._length = 1;
    msg.layout.dim._buffer = &dim;
    msg.layout.dim._release = false;
    msg.data._maximum = msg.data._length = static_cast<std::uint32_t>(n);
    msg.data._buffer = data_.data();
    msg.data._release = false;
    dds_write(cmd_writer_, &msg);
  }

  void SendStatus(const ControllerStatus& s) override { WriteStatus(status_writer_, s); }
  void SendEstimate(const double* p, const double* q, std::int64_t stamp_us) override {
    tf_.Write(p, q, stamp_us);
  }
  bool WantsPlans() const override { return true; }
  void SendPlan(const RootPaths& paths, std::int64_t stamp_us) override {
    path_.Write(paths, stamp_us);
  }

  int Poll(double timeout_s, ControllerEvents& events) override {
    dds_.Wait(timeout_s);
    // IMU samples and joint states, each converted as it is taken (their sequences are on
    // loan), then delivered in stamp order: an IMU before the joint state of its time.
    int imus = 0, joints = 0;
    int n = TakeAll<sensor_msgs_msg_dds__Imu_>(
        imu_reader_, [&](const sensor_msgs_msg_dds__Imu_& m, const dds_sample_info_t&) {
          if (imus < kBatch) ReadImu(m, &imu_[imus++]);
        });
    n += TakeAll<sensor_msgs_msg_dds__JointState_>(
        joints_reader_, [&](const sensor_msgs_msg_dds__JointState_& m, const dds_sample_info_t&) {
          if (joints < kBatch) ReadJoints(m, &joints_[joints++]);
        });
    n += mocap_.Take(bounds_.limits, &part_, events);
    n += operator_.Take(bounds_.limits, events);
    int i = 0;
    for (int j = 0; j < joints; ++j) {
      for (; i < imus && imu_[i].stamp_us <= joints_[j].stamp_us; ++i) Deliver(imu_[i], events);
      Deliver(joints_[j], events);
    }
    for (; i < imus; ++i) Deliver(imu_[i], events);
    return n;
  }

 private:
  struct Part {
    bool imu = false;
    const char* bad = nullptr;  // the rejected field, or nullptr
    std::int64_t stamp_us = 0;
    std::array<double, kMaxJoints> q{}, qd{};
    std::array<double, 3> gyro{}, accel{};
  };

  void ReadImu(const sensor_msgs_msg_dds__Imu_& m, Part* p) const {
    const MessageLimits& l = bounds_.limits;
    p->imu = true;
    p->stamp_us = StampOf(m.header.stamp);
    const double q[4] = {m.orientation.w, m.orientation.x, m.orientation.y, m.orientation.z};
    p->gyro = {m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z};
    p->accel = {m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z};
    p->bad = !UnitQuat(q, l.quat_norm_tolerance)                         ? "imu.orientation"
             : !AllWithin(p->gyro.data(), 3, -l.omega_max, l.omega_max)  ? "imu.angular_velocity"
             : !AllWithin(p->accel.data(), 3, -l.accel_max, l.accel_max) ? "imu.linear_acceleration"
                                                                         : nullptr;
  }

  void ReadJoints(const sensor_msgs_msg_dds__JointState_& m, Part* p) {
    const MessageLimits& l = bounds_.limits;
    p->imu = false;
    p->bad = nullptr;
    p->stamp_us = StampOf(m.header.stamp);
    const std::uint32_t count = m.name._length;
    if (m.position._length != count || m.velocity._length != count) {
      p->bad = "joint_states (position and velocity must have one value per name)";
      return;
    }
    for (int i = 0; i < bounds_.joints; ++i) {
      // The index found last time, else a search by name (a driver may order joints its way).
      int k = index_[i];
      if (k < 0 || k >= static_cast<int>(count) || !m.name._buffer[k] ||
          names_[i] != m.name._buffer[k]) {
        k = -1;
        for (std::uint32_t x = 0; x < count && k < 0; ++x)
          if (m.name._buffer[x] && names_[i] == m.name._buffer[x]) k = static_cast<int>(x);
        index_[i] = k;
      }
      if (k < 0) {
        p->bad = "joint_states.name (a joint of the model is missing)";
        return;
      }
      const double q = m.position._buffer[k], qd = m.velocity._buffer[k];
      if (!Within(q, bounds_.q_lo[i], bounds_.q_hi[i])) {
        p->bad = "joint_states.position";
        return;
      }
      if (!Within(qd, -l.qd_max, l.qd_max)) {
        p->bad = "joint_states.velocity";
        return;
      }
      p->q[i] = q;
      p->qd[i] = qd;
    }
  }

  void Deliver(const Part& p, ControllerEvents& events) {
    if (p.bad) return events.OnRejected(p.imu ? StateChannel::kImu : StateChannel::kJoints, p.bad);
    if (p.imu) {
      part_.gyro = p.gyro;
      part_.accel = p.accel;
      part_.contact.fill(false);  // ros2_control reports no foot contact
      return events.OnImu(part_, p.stamp_us);
    }
    part_.q = p.q;
    part_.qd = p.qd;
    part_.time = static_cast<double>(p.stamp_us) * 1e-6;
    events.OnJoints(part_, p.stamp_us);
  }

  std::vector<std::string> names_;
  JointBounds bounds_;
  Endpoints dds_;
  MocapIn mocap_;
  TfOut tf_;
  PathOut path_;
  OperatorIn operator_;
  dds_entity_t joints_reader_ = 0, imu_reader_ = 0, cmd_writer_ = 0, status_writer_ = 0;
  std::array<int, kMaxJoints> index_{};
  std::array<Part, kBatch> imu_{}, joints_{};
  std::array<double, kMaxJoints> data_{};
  char label_[40] = {};
  SensorSample part_;
};

// --- the robot's end ------------------------------------------------------------------------

class RobotEnd final : public RobotTransport {
 public:
  RobotEnd(const DdsConfig& c, const mjModel* m)
      : names_((CheckTopics(c), JointNames(m))),
        bounds_(BoundsOf(c, m)),
        gains_(ServoGainsOf(m, names_, "bridge.dds.profile")),
        dds_(c),
        mocap_(dds_, c) {
    for (int i = 0; i < m->nu; ++i) name_ptrs_[i] = const_cast<char*>(names_[i].c_str());
    joints_writer_ =
        dds_.Writer(dds_.Topic(&sensor_msgs_msg_dds__JointState__desc, c.joint_states_topic));
    imu_writer_ = dds_.Writer(dds_.Topic(&sensor_msgs_msg_dds__Imu__desc, c.imu_topic));
    cmd_reader_ =
        dds_.Reader(dds_.Topic(&std_msgs_msg_dds__Float64MultiArray__desc, c.commands_topic));
    status_reader_ =
        dds_.Reader(dds_.Topic(&diagnostic_msgs_msg_dds__DiagnosticArray__desc, c.status_topic));
  }

  void SendImu(const SensorSample& s, const double* imu_quat, std::int64_t) override {
    char frame[] = "imu";
    sensor_msgs_msg_dds__Imu_ m{};
    m.header.stamp = TimeOf(ToMicros(s.time));
    m.header.frame_id = frame;
    m.orientation = {imu_quat[1], imu_quat[2], imu_quat[3], imu_quat[0]};
    m.angular_velocity = {s.gyro[0], s.gyro[1], s.gyro[2]};
    m.linear_acceleration = {s.accel[0], s.accel[1], s.accel[2]};
    dds_write(imu_writer_, &m);
  }

  void SendJoints(const SensorSample& s, const double* tau_est, std::int64_t) override {
    const auto n = static_cast<std::uint32_t>(bounds_.joints);
    char frame[] = "";
    sensor_msgs_msg_dds__JointState_ m{};
    m.header.stamp = TimeOf(ToMicros(s.time));
    m.header.frame_id = frame;
    auto seq = [n](auto& field, auto* buffer) {
      field._maximum = field._length = n;
      field._buffer = buffer;
      field._release = false;
    };
    std::copy(s.q.begin(), s.q.begin() + n, q_.begin());
    std::copy(s.qd.begin(), s.qd.begin() + n, qd_.begin());
    std::copy(tau_est, tau_est + n, tau_.begin());
    seq(m.name, name_ptrs_.data());
    seq(m.position, q_.data());
    seq(m.velocity, qd_.data());
    seq(m.effort, tau_.data());
    last_state_us_ = ToMicros(s.time);
    dds_write(joints_writer_, &m);
  }

  void SendMocap(const SensorSample& s, bool box_valid) override { mocap_.Write(s, box_valid); }

  int Poll(double timeout_s, RobotEvents& events) override {
    dds_.Wait(timeout_s);
    int n = TakeAll<std_msgs_msg_dds__Float64MultiArray_>(
        cmd_reader_, [&](const std_msgs_msg_dds__Float64MultiArray_& m,
                         const dds_sample_info_t& info) { Receive(m, info, events); });
    n += TakeAll<diagnostic_msgs_msg_dds__DiagnosticArray_>(
        status_reader_,
        [&](const diagnostic_msgs_msg_dds__DiagnosticArray_& m, const dds_sample_info_t&) {
          ControllerStatus s;
          if (ReadStatus(m, &s)) events.OnStatus(s);
        });
    return n;
  }

 private:
  void Receive(const std_msgs_msg_dds__Float64MultiArray_& m, const dds_sample_info_t& info,
               RobotEvents& events) {
    if (publisher_.Refuses(info)) return events.OnTargetsRejected("commands: a second publisher");
    if (m.data._length != static_cast<std::uint32_t>(bounds_.joints) || m.layout.data_offset != 0)
      return events.OnTargetsRejected("commands.data (one target per joint, no offset)");
    PdCommand c;
    for (int i = 0; i < bounds_.joints; ++i) {
      // Within the joint range, widened by what the controller's torque limit may make of a
      // target while the joint moves (tau_max / kp), as on the Unitree profiles.
      const double q = m.data._buffer[i];
      const double slack = gains_.kp[i] > 0 ? bounds_.limits.tau_max / gains_.kp[i] : 0.0;
      if (!Within(q, bounds_.q_lo[i] - slack, bounds_.q_hi[i] + slack))
        return events.OnTargetsRejected("commands.data");
      c.q_des[i] = q;
      c.kp[i] = gains_.kp[i];
      c.kd[i] = gains_.kd[i];
    }
    publisher_.Accepted(info);
    // The answered state's stamp, if the sender put it in the layout; else the last state's.
    std::int64_t stamp_us = last_state_us_;
    if (m.layout.dim._length > 0 && m.layout.dim._buffer[0].label &&
        std::strncmp(m.layout.dim._buffer[0].label, kStampLabel, sizeof(kStampLabel) - 1) == 0)
      stamp_us = std::strtoll(m.layout.dim._buffer[0].label + sizeof(kStampLabel) - 1, nullptr, 10);
    events.OnTargets(c, stamp_us);
  }

  std::vector<std::string> names_;
  JointBounds bounds_;
  ServoGains gains_;
  Endpoints dds_;
  MocapOut mocap_;
  dds_entity_t joints_writer_ = 0, imu_writer_ = 0, cmd_reader_ = 0, status_reader_ = 0;
  std::array<char*, kMaxJoints> name_ptrs_{};
  std::array<double, kMaxJoints> q_{}, qd_{}, tau_{};
  std::int64_t last_state_us_ = 0;
  OnePublisher publisher_;
};

}  // namespace

std::unique_ptr<ControllerTransport> MakeRos2ControlControllerTransport(const DdsConfig& c,
                                                                        const mjModel* model) {
  return std::make_unique<ControllerEnd>(c, model);
}

std::unique_ptr<RobotTransport> MakeRos2ControlRobotTransport(const DdsConfig& c,
                                                              const mjModel* model) {
  return std::make_unique<RobotEnd>(c, model);
}

}  // namespace wbmppi
