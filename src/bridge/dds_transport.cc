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

#include "dds_endpoints.h"
#include "ros2_control_transport.h"
#include "ros2_msgs.h"
#include "unitree_messages.h"
#include "wbmppi/bridge/messages.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/config/io_error.h"

namespace wbmppi {

namespace {

using namespace dds;  // NOLINT: the shared DDS pieces (dds_endpoints.h)

constexpr float kPosStop = 2.146e9f;  // Unitree's "no position target" (PosStopF)
constexpr float kVelStop = 16000.0f;  // and "no velocity target" (VelStopF)
constexpr std::uint8_t kServoOn = 0x01;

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

// Joint ranges and the actuator -> slot map of a model on a profile.
struct JointMap {
  int joints = 0;
  std::array<int, kMaxJoints> slot{};
  std::array<double, kMaxJoints> q_lo{}, q_hi{};
  MessageLimits limits;  // the other bounds (velocities, torques, gains, IMU)
};

// Validates the config against the model before anything reaches the network.
JointMap MapJoints(const DdsConfig& c, const mjModel* m, int slots, double tolerance_rad = 0.2) {
  CheckTopic(c.lowstate_topic, "lowstate_topic");
  CheckTopic(c.lowcmd_topic, "lowcmd_topic");
  CheckTopic(c.mocap_topic, "mocap_topic");
  CheckTopic(c.box_topic, "box_topic");
  CheckTopic(c.status_topic, "status_topic");
  CheckTopic(c.tf_topic, "tf_topic");
  CheckTopic(c.goal_topic, "goal_topic");
  CheckTopic(c.plan_topic, "plan_topic");
  CheckTopic(c.command_topic, "command_topic");
  JointMap map;
  map.joints = m->nu;
  map.limits.kp_max = c.kp_max;
  map.limits.kd_max = c.kd_max;
  map.limits.tau_max = c.tau_max;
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
    // States first, then the poses: everything sent before a state has arrived before it, so a
    // state's mocap is delivered ahead of it, as over LCM.
    int states = 0;
    int n = TakeAll<typename P::State>(state_reader_,
                                       [&](const typename P::State& m, const dds_sample_info_t&) {
                                         if (states < kBatch) states_[states++] = m;
                                       });
    n += mocap_.Take(map_.limits, &part_, events);
    n += operator_.Take(map_.limits, events);
    for (int i = 0; i < states; ++i) Deliver(states_[i], events);
    return n;
  }

 private:
  void Reject(ControllerEvents& events, StateChannel channel, const char* message,
              const char* field) {
    error_ = std::string(message) + field;
    events.OnRejected(channel, error_.c_str());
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
  MocapIn mocap_{dds_, c_};
  TfOut tf_{dds_, c_};
  PathOut path_{dds_, c_};
  OperatorIn operator_{dds_, c_};
  dds_entity_t state_reader_ = 0, cmd_writer_ = 0, status_writer_ = 0;
  typename P::Cmd cmd_{};
  std::array<typename P::State, kBatch> states_{};
  SensorSample part_;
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
    RollPitchYaw(imu_quat, imu.rpy);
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
  void SendMocap(const SensorSample& s, bool box_valid) override { mocap_.Write(s, box_valid); }

  int Poll(double timeout_s, RobotEvents& events) override {
    dds_.Wait(timeout_s);
    int n = TakeAll<typename P::Cmd>(
        cmd_reader_,
        [&](const typename P::Cmd& m, const dds_sample_info_t& info) { Receive(m, info, events); });
    n += TakeAll<diagnostic_msgs_msg_dds__DiagnosticArray_>(
        status_reader_,
        [&](const diagnostic_msgs_msg_dds__DiagnosticArray_& m, const dds_sample_info_t&) {
          ControllerStatus s;
          if (ReadStatus(m, &s)) events.OnStatus(s);
        });
    return n;
  }

 private:
  void Receive(const typename P::Cmd& m, const dds_sample_info_t& info, RobotEvents& events) {
    // One controller at a time: another publisher's commands are rejected while the first is
    // alive (it has written within the last half second).
    if (publisher_.Refuses(info)) return events.OnTargetsRejected("lowcmd: a second publisher");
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
      const char* bad = mc.mode != kServoOn             ? "motor_cmd.mode"
                        : !Within(mc.kp, 0.0, l.kp_max) ? "motor_cmd.kp"
                        : !Within(mc.kd, 0.0, l.kd_max) ? "motor_cmd.kd"
                        : !std::isfinite(mc.q)          ? "motor_cmd.q"
                        : mc.kp > 0 && !Within(mc.q, map_.q_lo[i] - l.tau_max / mc.kp,
                                               map_.q_hi[i] + l.tau_max / mc.kp)
                            ? "motor_cmd.q"
                        : !Within(mc.dq, -l.qd_max, l.qd_max)    ? "motor_cmd.dq"
                        : !Within(mc.tau, -l.tau_max, l.tau_max) ? "motor_cmd.tau"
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
    publisher_.Accepted(info);
    const std::uint32_t tick = AnsweredTick(m);
    std::int64_t stamp_us = std::int64_t(tick) * 1000;
    for (const auto& [t, us] : ticks_)
      if (t == tick && us >= 0) stamp_us = us;
    events.OnTargets(c, stamp_us);
  }

  DdsConfig c_;
  JointMap map_;
  Endpoints dds_;
  MocapOut mocap_{dds_, c_};
  dds_entity_t state_writer_ = 0, cmd_reader_ = 0, status_reader_ = 0;
  typename P::State state_{};
  std::array<std::pair<std::uint32_t, std::int64_t>, 16> ticks_{};  // recent (tick, stamp_us)
  std::size_t next_tick_ = 0;
  OnePublisher publisher_;
  std::string error_;
};

}  // namespace

void SendDdsOperatorCommand(const DdsConfig& config, OperatorCommand command, double timeout_s) {
  WriteOperatorCommand(config, OperatorCommandName(command), timeout_s);
}

std::unique_ptr<ControllerTransport> MakeDdsControllerTransport(const BridgeConfig& config,
                                                                const mjModel* model) {
  if (config.dds.profile == DdsProfile::kRos2Control)
    return MakeRos2ControlControllerTransport(config.dds, model);
  if (config.dds.profile == DdsProfile::kUnitreeHg)
    return std::make_unique<DdsControllerTransport<HgProfile>>(config.dds, model);
  return std::make_unique<DdsControllerTransport<GoProfile>>(config.dds, model);
}

std::unique_ptr<RobotTransport> MakeDdsRobotTransport(const BridgeConfig& config,
                                                      const mjModel* model) {
  if (config.dds.profile == DdsProfile::kRos2Control)
    return MakeRos2ControlRobotTransport(config.dds, model);
  if (config.dds.profile == DdsProfile::kUnitreeHg)
    return std::make_unique<DdsRobotTransport<HgProfile>>(config.dds, model);
  return std::make_unique<DdsRobotTransport<GoProfile>>(config.dds, model);
}

}  // namespace wbmppi
