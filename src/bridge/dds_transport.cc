#include "wbmppi/bridge/dds_transport.h"

#include <dds/dds.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <string>

#include "ros2_msgs.h"
#include "unitree_messages.h"
#include "wbmppi/bridge/messages.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/config/io_error.h"

namespace wbmppi {

namespace {

constexpr float kPosStop = 2.146e9f;  // Unitree's "no position target" (PosStopF)
constexpr float kVelStop = 16000.0f;  // and "no velocity target" (VelStopF)
constexpr std::uint8_t kServoOn = 0x01;
constexpr int kBatch = 16;  // samples taken per dds_take

// The two profiles' generated types and sizes.
struct GoProfile {
  using Cmd = unitree_go_msg_dds__LowCmd_;
  using State = unitree_go_msg_dds__LowState_;
  static constexpr int kSlots = 20;
  static const dds_topic_descriptor_t* CmdType() { return &unitree_go_msg_dds__LowCmd__desc; }
  static const dds_topic_descriptor_t* StateType() { return &unitree_go_msg_dds__LowState__desc; }
};
struct HgProfile {
  using Cmd = unitree_hg_msg_dds__LowCmd_;
  using State = unitree_hg_msg_dds__LowState_;
  static constexpr int kSlots = 35;
  static const dds_topic_descriptor_t* CmdType() { return &unitree_hg_msg_dds__LowCmd__desc; }
  static const dds_topic_descriptor_t* StateType() { return &unitree_hg_msg_dds__LowState__desc; }
};

// Domains created with an interface setting, shared by the transports of one process.
std::mutex g_domains_mutex;
std::map<int, std::pair<dds_entity_t, int>> g_domains;  // id -> (domain, users)

std::string Error(const char* what, dds_return_t rc) {
  return std::string("bridge.dds: ") + what + ": " + dds_strretcode(rc);
}

// A participant on the configured domain (and, with `interface`, a domain restricted to it).
class Participant {
 public:
  explicit Participant(const DdsConfig& c) : domain_id_(c.domain_id) {
    if (!c.interface.empty()) {
      for (char ch : c.interface)
        if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' || ch == '_'))
          throw ConfigError("field 'bridge.dds.interface': '" + c.interface +
                            "' is not an interface name");
      std::lock_guard<std::mutex> lock(g_domains_mutex);
      auto it = g_domains.find(domain_id_);
      if (it == g_domains.end()) {
        const std::string xml =
            "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface name=\"" +
            c.interface + "\"/></Interfaces></General></Domain></CycloneDDS>";
        const dds_entity_t d =
            dds_create_domain(static_cast<dds_domainid_t>(domain_id_), xml.c_str());
        if (d < 0) throw IoError(Error(("cannot use interface '" + c.interface + "'").c_str(), d));
        it = g_domains.emplace(domain_id_, std::make_pair(d, 0)).first;
      }
      ++it->second.second;
      shared_domain_ = true;
    }
    participant_ =
        dds_create_participant(static_cast<dds_domainid_t>(domain_id_), nullptr, nullptr);
    if (participant_ < 0) {
      Release();
      throw IoError(Error("cannot create a participant", participant_));
    }
  }
  ~Participant() {
    dds_delete(participant_);
    Release();
  }
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  dds_entity_t get() const { return participant_; }

 private:
  void Release() {
    if (!shared_domain_) return;
    std::lock_guard<std::mutex> lock(g_domains_mutex);
    auto it = g_domains.find(domain_id_);
    if (it != g_domains.end() && --it->second.second == 0) {
      dds_delete(it->second.first);
      g_domains.erase(it);
    }
    shared_domain_ = false;
  }
  int domain_id_;
  bool shared_domain_ = false;
  dds_entity_t participant_ = 0;
};

// Readers and writers with the configured QoS.
class Endpoints {
 public:
  Endpoints(const DdsConfig& c) : participant_(c), qos_(dds_create_qos()) {
    dds_qset_reliability(qos_, c.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                         DDS_MSECS(100));
    dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, c.history_depth);
    dds_qset_durability(qos_, DDS_DURABILITY_VOLATILE);
    waitset_ = dds_create_waitset(participant_.get());
    if (waitset_ < 0) throw IoError(Error("cannot create a waitset", waitset_));
  }
  ~Endpoints() { dds_delete_qos(qos_); }
  Endpoints(const Endpoints&) = delete;
  Endpoints& operator=(const Endpoints&) = delete;

  dds_entity_t Topic(const dds_topic_descriptor_t* type, const std::string& name) {
    const dds_entity_t t =
        dds_create_topic(participant_.get(), type, name.c_str(), nullptr, nullptr);
    if (t < 0) throw IoError(Error(("cannot create topic " + name).c_str(), t));
    return t;
  }
  dds_entity_t Writer(dds_entity_t topic) {
    const dds_entity_t w = dds_create_writer(participant_.get(), topic, qos_, nullptr);
    if (w < 0) throw IoError(Error("cannot create a writer", w));
    return w;
  }
  dds_entity_t Reader(dds_entity_t topic) {
    const dds_entity_t r = dds_create_reader(participant_.get(), topic, qos_, nullptr);
    if (r < 0) throw IoError(Error("cannot create a reader", r));
    const dds_entity_t cond = dds_create_readcondition(r, DDS_ANY_STATE);
    if (cond < 0 || dds_waitset_attach(waitset_, cond, r) < 0)
      throw IoError(Error("cannot wait on a reader", cond));
    return r;
  }
  // Waits up to timeout_s for data on any reader (returns at once for timeout_s <= 0).
  void Wait(double timeout_s) {
    if (timeout_s <= 0) return;
    dds_waitset_wait(waitset_, nullptr, 0, static_cast<dds_duration_t>(timeout_s * 1e9));
  }

 private:
  Participant participant_;
  dds_qos_t* qos_;
  dds_entity_t waitset_ = 0;
};

// Takes every valid sample on `reader`, in order, calling f(sample, info). Returns the count.
template <class T, class F>
int TakeAll(dds_entity_t reader, F&& f) {
  int total = 0;
  while (true) {
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    const int n = dds_take(reader, samples, infos, kBatch, kBatch);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      f(*static_cast<const T*>(samples[i]), infos[i]);
      ++total;
    }
    dds_return_loan(reader, samples, n);
    if (n < kBatch) break;
  }
  return total;
}

// Joint ranges and the actuator -> slot map of a model on a profile.
struct JointMap {
  int joints = 0;
  std::array<int, kMaxJoints> slot{};
  std::array<double, kMaxJoints> q_lo{}, q_hi{};
  MessageLimits limits;  // the other bounds (velocities, torques, gains, IMU)
};

void CheckTopic(const std::string& name, const char* field) {
  if (name.empty() || name.find_first_of(" \t\n#*?") != std::string::npos)
    throw ConfigError(std::string("field 'bridge.dds.") + field + "': '" + name +
                      "' is not a DDS topic name (e.g. rt/lowcmd)");
}

// Validates the config against the model before anything reaches the network.
JointMap MapJoints(const DdsConfig& c, const mjModel* m, int slots, double tolerance_rad = 0.2) {
  CheckTopic(c.lowstate_topic, "lowstate_topic");
  CheckTopic(c.lowcmd_topic, "lowcmd_topic");
  CheckTopic(c.mocap_topic, "mocap_topic");
  CheckTopic(c.box_topic, "box_topic");
  CheckTopic(c.status_topic, "status_topic");
  JointMap map;
  map.joints = m->nu;
  if (m->nu > slots || m->nu > kMaxJoints)
    throw ConfigError(std::string("field 'bridge.dds.profile': ") +
                      (c.profile == DdsProfile::kUnitreeHg ? "unitree_hg" : "unitree_go") +
                      " carries " + std::to_string(slots) + " motors; the model has " +
                      std::to_string(m->nu) + " actuators");
  if (!c.motor_slots.empty() && static_cast<int>(c.motor_slots.size()) != m->nu)
    throw ConfigError("field 'bridge.dds.motor_slots': " + std::to_string(c.motor_slots.size()) +
                      " entries; the model has " + std::to_string(m->nu) +
                      " actuators (one slot each, or none for slot i = actuator i)");
  std::array<bool, 64> used{};
  for (int i = 0; i < m->nu; ++i) {
    const int s = c.motor_slots.empty() ? i : c.motor_slots[i];
    if (s >= slots || used[s])
      throw ConfigError("field 'bridge.dds.motor_slots[" + std::to_string(i) + "]': slot " +
                        std::to_string(s) +
                        (s >= slots ? " is past the profile's " + std::to_string(slots) + " slots"
                                    : " is used twice"));
    used[s] = true;
    map.slot[i] = s;
    const int jnt = m->actuator_trnid[2 * i];
    map.q_lo[i] = (m->jnt_limited[jnt] ? m->jnt_range[2 * jnt] : -M_PI) - tolerance_rad;
    map.q_hi[i] = (m->jnt_limited[jnt] ? m->jnt_range[2 * jnt + 1] : M_PI) + tolerance_rad;
  }
  return map;
}

bool Within(double x, double lo, double hi) { return x >= lo && x <= hi; }  // false for NaN

template <class T>
bool AllWithin(const T* x, int n, double lo, double hi) {
  for (int i = 0; i < n; ++i)
    if (!Within(x[i], lo, hi)) return false;
  return true;
}

template <class T>
bool UnitQuat(const T* q, double tolerance) {
  double n2 = 0;
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(q[i])) return false;
    n2 += double(q[i]) * double(q[i]);
  }
  return std::abs(std::sqrt(n2) - 1.0) <= tolerance;
}

std::int64_t StampOf(const builtin_interfaces_msg_dds__Time_& t) {
  return std::int64_t(t.sec) * 1000000 + std::int64_t(t.nanosec / 1000);
}

builtin_interfaces_msg_dds__Time_ TimeOf(std::int64_t stamp_us) {
  builtin_interfaces_msg_dds__Time_ t;
  t.sec = static_cast<std::int32_t>(stamp_us / 1000000);
  t.nanosec = static_cast<std::uint32_t>((stamp_us % 1000000) * 1000);
  return t;
}

std::uint32_t TickOf(std::int64_t stamp_us) {
  return static_cast<std::uint32_t>((stamp_us + 500) / 1000);
}

// Profile-specific parts of LowCmd_ and LowState_.
void Frame(unitree_go_msg_dds__LowCmd_* m, std::uint8_t) {
  m->head[0] = 0xFE;
  m->head[1] = 0xEF;
  m->level_flag = 0xFF;
}
void Frame(unitree_hg_msg_dds__LowCmd_* m, std::uint8_t mode_machine) {
  m->mode_pr = 0;
  m->mode_machine = mode_machine;
}
const char* CheckFrame(const unitree_go_msg_dds__LowCmd_& m) {
  if (m.head[0] != 0xFE || m.head[1] != 0xEF) return "head";
  if (m.level_flag != 0xFF) return "level_flag";
  return nullptr;
}
const char* CheckFrame(const unitree_hg_msg_dds__LowCmd_&) { return nullptr; }
std::uint32_t& AnsweredTick(unitree_go_msg_dds__LowCmd_& m) { return m.reserve; }
std::uint32_t& AnsweredTick(unitree_hg_msg_dds__LowCmd_& m) { return m.reserve[0]; }
std::uint32_t AnsweredTick(const unitree_go_msg_dds__LowCmd_& m) { return m.reserve; }
std::uint32_t AnsweredTick(const unitree_hg_msg_dds__LowCmd_& m) { return m.reserve[0]; }
std::uint8_t ModeMachine(const unitree_go_msg_dds__LowState_&) { return 0; }
std::uint8_t ModeMachine(const unitree_hg_msg_dds__LowState_& m) { return m.mode_machine; }
void Contacts(const unitree_go_msg_dds__LowState_& m, int threshold, SensorSample* s) {
  for (int k = 0; k < 4 && k < kMaxFeet; ++k) s->contact[k] = m.foot_force[k] > threshold;
}
void Contacts(const unitree_hg_msg_dds__LowState_&, int, SensorSample* s) {
  s->contact.fill(false);
}
void SetContacts(const SensorSample& s, unitree_go_msg_dds__LowState_* m) {
  for (int k = 0; k < 4 && k < kMaxFeet; ++k) m->foot_force[k] = s.contact[k] ? 100 : 0;
}
void SetContacts(const SensorSample&, unitree_hg_msg_dds__LowState_*) {}
void StateFrame(unitree_go_msg_dds__LowState_* m) {
  m->head[0] = 0xFE;
  m->head[1] = 0xEF;
  m->level_flag = 0xFF;
}
void StateFrame(unitree_hg_msg_dds__LowState_*) {}

// --- the controller's end -------------------------------------------------------------------

template <class P>
class DdsControllerTransport final : public ControllerTransport {
 public:
  DdsControllerTransport(const DdsConfig& c, const mjModel* m)
      : c_(c), map_(MapJoints(c, m, P::kSlots)), dds_(c) {
    state_reader_ = dds_.Reader(dds_.Topic(P::StateType(), c.lowstate_topic));
    box_reader_ = dds_.Reader(dds_.Topic(&geometry_msgs_msg_dds__PoseStamped__desc, c.box_topic));
    pose_reader_ =
        dds_.Reader(dds_.Topic(&geometry_msgs_msg_dds__PoseStamped__desc, c.mocap_topic));
    cmd_writer_ = dds_.Writer(dds_.Topic(P::CmdType(), c.lowcmd_topic));
    status_writer_ =
        dds_.Writer(dds_.Topic(&diagnostic_msgs_msg_dds__DiagnosticArray__desc, c.status_topic));
  }

  void SendTargets(const PdCommand& command, std::int64_t stamp_us, std::int64_t) override {
    std::memset(&cmd_, 0, sizeof(cmd_));
    Frame(&cmd_, mode_machine_);
    for (auto& mc : cmd_.motor_cmd) {
      mc.q = kPosStop;
      mc.dq = kVelStop;
    }
    for (int i = 0; i < map_.joints; ++i) {
      auto& mc = cmd_.motor_cmd[map_.slot[i]];
      mc.mode = kServoOn;
      mc.q = static_cast<float>(command.q_des[i]);
      mc.dq = static_cast<float>(command.qd_des[i]);
      mc.tau = static_cast<float>(command.tau_ff[i]);
      mc.kp = static_cast<float>(command.kp[i]);
      mc.kd = static_cast<float>(command.kd[i]);
    }
    AnsweredTick(cmd_) = TickOf(stamp_us);
    cmd_.crc = CommandCrc(cmd_);
    if (c_.corrupt_crc_every > 0 && ++sent_ % c_.corrupt_crc_every == 0) cmd_.crc ^= 0x1u;
    dds_write(cmd_writer_, &cmd_);
  }

  void SendStatus(const ControllerStatus& s) override {
    // Not the hot path (status_rate_hz, and on a mode change): plain strings.
    const std::string mode = std::to_string(s.mode), rate = std::to_string(s.planning_rate_hz),
                      iterations = std::to_string(s.iterations),
                      overruns = std::to_string(s.overruns), rejected = std::to_string(s.rejected),
                      phase = std::to_string(s.phase),
                      completed = std::to_string(s.phases_completed),
                      stamp = std::to_string(s.timestamp_us);
    std::string reason = s.reason, error = s.last_error;
    char k_mode[] = "mode", k_rate[] = "planning_rate_hz", k_it[] = "iterations",
         k_over[] = "overruns", k_rej[] = "rejected", k_phase[] = "phase",
         k_done[] = "phases_completed", k_err[] = "last_error", k_stamp[] = "timestamp_us";
    diagnostic_msgs_msg_dds__KeyValue_ kv[] = {{k_mode, const_cast<char*>(mode.c_str())},
                                               {k_rate, const_cast<char*>(rate.c_str())},
                                               {k_it, const_cast<char*>(iterations.c_str())},
                                               {k_over, const_cast<char*>(overruns.c_str())},
                                               {k_rej, const_cast<char*>(rejected.c_str())},
                                               {k_phase, const_cast<char*>(phase.c_str())},
                                               {k_done, const_cast<char*>(completed.c_str())},
                                               {k_err, error.data()},
                                               {k_stamp, const_cast<char*>(stamp.c_str())}};
    char name[] = "wbmppi/controller", hw[] = "wbmppi", frame[] = "";
    diagnostic_msgs_msg_dds__DiagnosticStatus_ status{};
    status.level = s.mode == 0 ? 0 : (s.mode == 1 ? 1 : 2);  // running OK, damping WARN, else ERROR
    status.name = name;
    status.message = reason.data();
    status.hardware_id = hw;
    status.values._maximum = status.values._length = sizeof(kv) / sizeof(kv[0]);
    status.values._buffer = kv;
    status.values._release = false;
    diagnostic_msgs_msg_dds__DiagnosticArray_ array{};
    array.header.stamp = TimeOf(s.timestamp_us);
    array.header.frame_id = frame;
    array.status._maximum = array.status._length = 1;
    array.status._buffer = &status;
    array.status._release = false;
    dds_write(status_writer_, &array);
  }

  int Poll(double timeout_s, ControllerEvents& events) override {
    dds_.Wait(timeout_s);
    // States first, then the poses: everything sent before a state has arrived before it, so a
    // state's mocap is delivered ahead of it, as over LCM.
    int states = 0;
    int n = TakeAll<typename P::State>(state_reader_,
                                       [&](const typename P::State& m, const dds_sample_info_t&) {
                                         if (states < kBatch) states_[states++] = m;
                                       });
    n += TakeAll<geometry_msgs_msg_dds__PoseStamped_>(
        box_reader_, [&](const geometry_msgs_msg_dds__PoseStamped_& m, const dds_sample_info_t&) {
          if (const char* bad = CheckPose(m))
            return Reject(events, StateChannel::kMocap, "box.", bad);
          box_ = {m.pose.position.x, m.pose.position.y, m.pose.position.z};
          have_box_ = true;
        });
    n += TakeAll<geometry_msgs_msg_dds__PoseStamped_>(
        pose_reader_, [&](const geometry_msgs_msg_dds__PoseStamped_& m, const dds_sample_info_t&) {
          if (const char* bad = CheckPose(m))
            return Reject(events, StateChannel::kMocap, "mocap.", bad);
          part_.mocap = true;
          part_.mocap_position = {m.pose.position.x, m.pose.position.y, m.pose.position.z};
          part_.mocap_quat = {m.pose.orientation.w, m.pose.orientation.x, m.pose.orientation.y,
                              m.pose.orientation.z};
          part_.box_position = box_;
          events.OnMocap(part_, have_box_, StampOf(m.header.stamp));
        });
    for (int i = 0; i < states; ++i) Deliver(states_[i], events);
    return n;
  }

 private:
  void Reject(ControllerEvents& events, StateChannel channel, const char* message,
              const char* field) {
    error_ = std::string(message) + field;
    events.OnRejected(channel, error_.c_str());
  }

  const char* CheckPose(const geometry_msgs_msg_dds__PoseStamped_& m) const {
    const double p[3] = {m.pose.position.x, m.pose.position.y, m.pose.position.z};
    if (!AllWithin(p, 3, -map_.limits.position_max, map_.limits.position_max))
      return "pose.position";
    const double q[4] = {m.pose.orientation.w, m.pose.orientation.x, m.pose.orientation.y,
                         m.pose.orientation.z};
    if (!UnitQuat(q, map_.limits.quat_norm_tolerance)) return "pose.orientation";
    return nullptr;
  }

  void Deliver(const typename P::State& m, ControllerEvents& events) {
    const std::int64_t stamp_us = std::int64_t(m.tick) * 1000;
    const MessageLimits& l = map_.limits;
    mode_machine_ = ModeMachine(m);
    // IMU first (the joints complete a state, as leg_control_data does over LCM).
    const auto& imu = m.imu_state;
    if (!UnitQuat(imu.quaternion, l.quat_norm_tolerance)) {
      Reject(events, StateChannel::kImu, "lowstate.", "imu_state.quaternion");
    } else if (!AllWithin(imu.gyroscope, 3, -l.omega_max, l.omega_max)) {
      Reject(events, StateChannel::kImu, "lowstate.", "imu_state.gyroscope");
    } else if (!AllWithin(imu.accelerometer, 3, -l.accel_max, l.accel_max)) {
      Reject(events, StateChannel::kImu, "lowstate.", "imu_state.accelerometer");
    } else {
      for (int k = 0; k < 3; ++k) {
        part_.gyro[k] = imu.gyroscope[k];
        part_.accel[k] = imu.accelerometer[k];
      }
      Contacts(m, c_.contact_threshold, &part_);
      events.OnImu(part_, stamp_us);
    }
    for (int i = 0; i < map_.joints; ++i) {
      const auto& ms = m.motor_state[map_.slot[i]];
      const char* bad = !Within(ms.q, map_.q_lo[i], map_.q_hi[i])    ? "motor_state.q"
                        : !Within(ms.dq, -l.qd_max, l.qd_max)        ? "motor_state.dq"
                        : !Within(ms.tau_est, -l.tau_max, l.tau_max) ? "motor_state.tau_est"
                                                                     : nullptr;
      if (bad) return Reject(events, StateChannel::kJoints, "lowstate.", bad);
      part_.q[i] = ms.q;
      part_.qd[i] = ms.dq;
    }
    part_.time = std::int64_t(m.tick) * 1e-3;
    events.OnJoints(part_, stamp_us);
  }

  DdsConfig c_;
  JointMap map_;
  Endpoints dds_;
  dds_entity_t state_reader_ = 0, box_reader_ = 0, pose_reader_ = 0, cmd_writer_ = 0,
               status_writer_ = 0;
  typename P::Cmd cmd_{};
  std::array<typename P::State, kBatch> states_{};
  SensorSample part_;
  std::array<double, 3> box_{};
  bool have_box_ = false;
  std::uint8_t mode_machine_ = 0;
  long sent_ = 0;
  std::string error_;
};

// --- the robot's end ------------------------------------------------------------------------

template <class P>
class DdsRobotTransport final : public RobotTransport {
 public:
  DdsRobotTransport(const DdsConfig& c, const mjModel* m)
      : c_(c), map_(MapJoints(c, m, P::kSlots)), dds_(c) {
    state_writer_ = dds_.Writer(dds_.Topic(P::StateType(), c.lowstate_topic));
    box_writer_ = dds_.Writer(dds_.Topic(&geometry_msgs_msg_dds__PoseStamped__desc, c.box_topic));
    pose_writer_ =
        dds_.Writer(dds_.Topic(&geometry_msgs_msg_dds__PoseStamped__desc, c.mocap_topic));
    cmd_reader_ = dds_.Reader(dds_.Topic(P::CmdType(), c.lowcmd_topic));
    status_reader_ =
        dds_.Reader(dds_.Topic(&diagnostic_msgs_msg_dds__DiagnosticArray__desc, c.status_topic));
    std::memset(&state_, 0, sizeof(state_));
    StateFrame(&state_);
  }

  void SendImu(const SensorSample& s, const double* imu_quat, std::int64_t) override {
    auto& imu = state_.imu_state;
    for (int k = 0; k < 4; ++k) imu.quaternion[k] = static_cast<float>(imu_quat[k]);
    for (int k = 0; k < 3; ++k) {
      imu.gyroscope[k] = static_cast<float>(s.gyro[k]);
      imu.accelerometer[k] = static_cast<float>(s.accel[k]);
    }
    const double w = imu_quat[0], x = imu_quat[1], y = imu_quat[2], z = imu_quat[3];
    imu.rpy[0] = static_cast<float>(std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)));
    imu.rpy[1] = static_cast<float>(std::asin(std::clamp(2 * (w * y - z * x), -1.0, 1.0)));
    imu.rpy[2] = static_cast<float>(std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)));
    SetContacts(s, &state_);
  }

  // One LowState_ per state: the encoders with the IMU of the last SendImu.
  void SendJoints(const SensorSample& s, const double* tau_est, std::int64_t) override {
    for (int i = 0; i < map_.joints; ++i) {
      auto& ms = state_.motor_state[map_.slot[i]];
      ms.mode = kServoOn;
      ms.q = static_cast<float>(s.q[i]);
      ms.dq = static_cast<float>(s.qd[i]);
      ms.tau_est = static_cast<float>(tau_est[i]);
    }
    const std::int64_t stamp_us = ToMicros(s.time);
    state_.tick = TickOf(stamp_us);
    ticks_[next_tick_++ % ticks_.size()] = {state_.tick, stamp_us};
    dds_write(state_writer_, &state_);
  }

  // The box's pose first, then the robot's (the controller pairs them in that order).
  void SendMocap(const SensorSample& s, bool box_valid) override {
    char frame[] = "world";
    geometry_msgs_msg_dds__PoseStamped_ p{};
    p.header.stamp = TimeOf(ToMicros(s.time));
    p.header.frame_id = frame;
    if (box_valid) {
      p.pose.position = {s.box_position[0], s.box_position[1], s.box_position[2]};
      p.pose.orientation = {0, 0, 0, 1};
      dds_write(box_writer_, &p);
    }
    p.pose.position = {s.mocap_position[0], s.mocap_position[1], s.mocap_position[2]};
    p.pose.orientation = {s.mocap_quat[1], s.mocap_quat[2], s.mocap_quat[3], s.mocap_quat[0]};
    dds_write(pose_writer_, &p);
  }

  int Poll(double timeout_s, RobotEvents& events) override {
    dds_.Wait(timeout_s);
    int n = TakeAll<typename P::Cmd>(
        cmd_reader_,
        [&](const typename P::Cmd& m, const dds_sample_info_t& info) { Receive(m, info, events); });
    n += TakeAll<diagnostic_msgs_msg_dds__DiagnosticArray_>(
        status_reader_,
        [&](const diagnostic_msgs_msg_dds__DiagnosticArray_& m, const dds_sample_info_t&) {
          if (m.status._length < 1) return;
          const auto& st = m.status._buffer[0];
          ControllerStatus s;
          s.reason = st.message ? st.message : "";
          for (std::uint32_t k = 0; k < st.values._length; ++k) {
            const std::string key = st.values._buffer[k].key ? st.values._buffer[k].key : "";
            const char* v = st.values._buffer[k].value ? st.values._buffer[k].value : "";
            if (key == "mode") s.mode = std::atoi(v);
            if (key == "planning_rate_hz") s.planning_rate_hz = std::atof(v);
            if (key == "iterations") s.iterations = std::atoll(v);
            if (key == "overruns") s.overruns = std::atoll(v);
            if (key == "rejected") s.rejected = std::atoll(v);
            if (key == "phase") s.phase = std::atoi(v);
            if (key == "phases_completed") s.phases_completed = std::atoi(v);
            if (key == "last_error") s.last_error = v;
            if (key == "timestamp_us") s.timestamp_us = std::atoll(v);
          }
          events.OnStatus(s);
        });
    return n;
  }

 private:
  void Receive(const typename P::Cmd& m, const dds_sample_info_t& info, RobotEvents& events) {
    // One controller at a time: another publisher's commands are rejected while the first is
    // alive (it has written within the last half second).
    const std::int64_t now_us = info.source_timestamp / 1000;
    if (publisher_ != 0 && info.publication_handle != publisher_ &&
        now_us - publisher_seen_us_ < 500000)
      return events.OnTargetsRejected("lowcmd: a second publisher");
    if (const char* bad = CheckFrame(m)) {
      error_ = std::string("lowcmd.") + bad;
      return events.OnTargetsRejected(error_.c_str());
    }
    if (m.crc != CommandCrc(m)) return events.OnTargetsRejected("lowcmd.crc");
    const MessageLimits& l = map_.limits;
    PdCommand c;
    for (int i = 0; i < map_.joints; ++i) {
      const auto& mc = m.motor_cmd[map_.slot[i]];
      if (mc.mode == 0) continue;  // motor off: no torque
      const char* bad = mc.mode != kServoOn                                      ? "motor_cmd.mode"
                        : !Within(mc.kp, 0.0, l.kp_max)                          ? "motor_cmd.kp"
                        : !Within(mc.kd, 0.0, l.kd_max)                          ? "motor_cmd.kd"
                        : !std::isfinite(mc.q)                                   ? "motor_cmd.q"
                        : mc.kp > 0 && !Within(mc.q, map_.q_lo[i], map_.q_hi[i]) ? "motor_cmd.q"
                        : !Within(mc.dq, -l.qd_max, l.qd_max)                    ? "motor_cmd.dq"
                        : !Within(mc.tau, -l.tau_max, l.tau_max)                 ? "motor_cmd.tau"
                                                                                 : nullptr;
      if (bad) {
        error_ = std::string("lowcmd.") + bad;
        return events.OnTargetsRejected(error_.c_str());
      }
      c.q_des[i] = mc.q;
      c.qd_des[i] = mc.dq;
      c.tau_ff[i] = mc.tau;
      c.kp[i] = mc.kp;
      c.kd[i] = mc.kd;
    }
    publisher_ = info.publication_handle;
    publisher_seen_us_ = now_us;
    const std::uint32_t tick = AnsweredTick(m);
    std::int64_t stamp_us = std::int64_t(tick) * 1000;
    for (const auto& [t, us] : ticks_)
      if (t == tick && us >= 0) stamp_us = us;
    events.OnTargets(c, stamp_us);
  }

  DdsConfig c_;
  JointMap map_;
  Endpoints dds_;
  dds_entity_t state_writer_ = 0, box_writer_ = 0, pose_writer_ = 0, cmd_reader_ = 0,
               status_reader_ = 0;
  typename P::State state_{};
  std::array<std::pair<std::uint32_t, std::int64_t>, 16> ticks_{};  // recent (tick, stamp_us)
  std::size_t next_tick_ = 0;
  dds_instance_handle_t publisher_ = 0;
  std::int64_t publisher_seen_us_ = 0;
  std::string error_;
};

}  // namespace

std::unique_ptr<ControllerTransport> MakeDdsControllerTransport(const BridgeConfig& config,
                                                                const mjModel* model) {
  if (config.dds.profile == DdsProfile::kUnitreeHg)
    return std::make_unique<DdsControllerTransport<HgProfile>>(config.dds, model);
  return std::make_unique<DdsControllerTransport<GoProfile>>(config.dds, model);
}

std::unique_ptr<RobotTransport> MakeDdsRobotTransport(const BridgeConfig& config,
                                                      const mjModel* model) {
  if (config.dds.profile == DdsProfile::kUnitreeHg)
    return std::make_unique<DdsRobotTransport<HgProfile>>(config.dds, model);
  return std::make_unique<DdsRobotTransport<GoProfile>>(config.dds, model);
}

}  // namespace wbmppi
