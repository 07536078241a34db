#include "wbmppi/bridge/lcm_transport.h"

#include <poll.h>

#include <chrono>
#include <cmath>
#include <exception>

#include "wbmppi/bridge/dds_transport.h"
#include "wbmppi/bridge/ros1_transport.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/config/io_error.h"

namespace wbmppi {

namespace {

lcm::LCM& Open(lcm::LCM& lcm, const std::string& url) {
  if (!lcm.good()) throw IoError("field 'bridge.url': cannot open LCM URL '" + url + "'");
  return lcm;
}

// Handles what is queued on `lcm`, waiting up to timeout_s for the first message.
int Handle(lcm::LCM& lcm, double timeout_s) {
  int handled = 0;
  if (timeout_s > 0) {
    const double s = std::floor(timeout_s);
    timespec ts{static_cast<time_t>(s), static_cast<long>((timeout_s - s) * 1e9)};
    pollfd pfd{lcm.getFileno(), POLLIN, 0};
    if (ppoll(&pfd, 1, &ts, nullptr) > 0 && (pfd.revents & POLLIN)) {
      lcm.handle();
      ++handled;
    }
  }
  while (lcm.handleTimeout(0) > 0) ++handled;
  return handled;
}

}  // namespace

LcmControllerTransport::LcmControllerTransport(const std::string& url, const MessageLimits& limits)
    : lcm_((CheckBridgeUrl(url), url)), limits_(limits) {
  Open(lcm_, url);
  lcm_.subscribe(channel::kLegData, &LcmControllerTransport::OnLeg, this);
  lcm_.subscribe(channel::kStateEstimator, &LcmControllerTransport::OnImu, this);
  lcm_.subscribe(channel::kMocap, &LcmControllerTransport::OnMocap, this);
  lcm_.subscribe(channel::kCommand, &LcmControllerTransport::OnCommand, this);
}

void LcmControllerTransport::SendTargets(const PdCommand& command, std::int64_t stamp_us,
                                         std::int64_t id) {
  ToMessage(command, stamp_us, id, &targets_);
  lcm_.publish(channel::kTargets, &targets_);
}

void LcmControllerTransport::SendStatus(const ControllerStatus& status) {
  controller_status_lcmt s;
  s.timestamp_us = status.timestamp_us;
  s.mode = static_cast<std::int8_t>(status.mode);
  s.reason = status.reason;
  s.planning_rate_hz = status.planning_rate_hz;
  s.iterations = status.iterations;
  s.overruns = status.overruns;
  s.rejected = status.rejected;
  s.phase = status.phase;
  s.phases_completed = status.phases_completed;
  s.last_error = status.last_error;
  lcm_.publish(channel::kStatus, &s);
}

void LcmControllerTransport::Reject(StateChannel channel, const char* message, const char* field) {
  error_ = std::string(message) + field;
  events_->OnRejected(channel, error_.c_str());
}

int LcmControllerTransport::Poll(double timeout_s, ControllerEvents& events) {
  events_ = &events;
  const int n = Handle(lcm_, timeout_s);
  events_ = nullptr;
  return n;
}

void LcmControllerTransport::OnLeg(const lcm::ReceiveBuffer*, const std::string&,
                                   const leg_control_data_lcmt* m) {
  if (const char* bad = Check(*m, limits_))
    return Reject(StateChannel::kJoints, "leg_control_data.", bad);
  FromMessage(*m, &part_);
  events_->OnJoints(part_, m->timestamp_us);
}

void LcmControllerTransport::OnImu(const lcm::ReceiveBuffer*, const std::string&,
                                   const state_estimator_lcmt* m) {
  if (const char* bad = Check(*m, limits_))
    return Reject(StateChannel::kImu, "state_estimator_data.", bad);
  FromMessage(*m, &part_);
  events_->OnImu(part_, m->timestamp_us);
}

void LcmControllerTransport::OnMocap(const lcm::ReceiveBuffer*, const std::string&,
                                     const mocap_pose_lcmt* m) {
  if (const char* bad = Check(*m, limits_))
    return Reject(StateChannel::kMocap, "wbmppi_mocap.", bad);
  FromMessage(*m, &part_);
  events_->OnMocap(part_, m->box_valid != 0, m->timestamp_us);
}

void LcmControllerTransport::OnCommand(const lcm::ReceiveBuffer*, const std::string&,
                                       const controller_command_lcmt* m) {
  if (const char* bad = Check(*m)) return Reject(StateChannel::kOperator, "wbmppi_command.", bad);
  events_->OnOperator(static_cast<OperatorCommand>(m->command));
}

LcmRobotTransport::LcmRobotTransport(const std::string& url, const MessageLimits& limits)
    : lcm_((CheckBridgeUrl(url), url)), limits_(limits) {
  Open(lcm_, url);
  lcm_.subscribe(channel::kTargets, &LcmRobotTransport::OnTargets, this);
  lcm_.subscribe(channel::kStatus, &LcmRobotTransport::OnStatus, this);
}

void LcmRobotTransport::SendJoints(const SensorSample& s, const double* tau_est, std::int64_t id) {
  const double level[4] = {1, 0, 0, 0};
  ToMessages(s, tau_est, level, id, &leg_, &imu_, &mocap_);
  lcm_.publish(channel::kLegData, &leg_);
}

void LcmRobotTransport::SendImu(const SensorSample& s, const double* imu_quat, std::int64_t id) {
  const double tau[kMaxJoints] = {};
  ToMessages(s, tau, imu_quat, id, &leg_, &imu_, &mocap_);
  lcm_.publish(channel::kStateEstimator, &imu_);
}

void LcmRobotTransport::SendMocap(const SensorSample& s, bool box_valid) {
  const double tau[kMaxJoints] = {}, level[4] = {1, 0, 0, 0};
  ToMessages(s, tau, level, 0, &leg_, &imu_, &mocap_);
  mocap_.box_valid = box_valid ? 1 : 0;
  lcm_.publish(channel::kMocap, &mocap_);
}

int LcmRobotTransport::Poll(double timeout_s, RobotEvents& events) {
  events_ = &events;
  const int n = Handle(lcm_, timeout_s);
  events_ = nullptr;
  return n;
}

void LcmRobotTransport::OnTargets(const lcm::ReceiveBuffer*, const std::string&,
                                  const pd_tau_targets_lcmt* m) {
  if (const char* bad = Check(*m, limits_)) return events_->OnTargetsRejected(bad);
  events_->OnTargets(FromMessage(*m), m->timestamp_us);
}

// True if both string lengths of an encoded controller_status_lcmt (8-byte hash, int64, int8,
// then string reason, 40 bytes of numbers, string last_error; big-endian int32 lengths that count
// the terminating NUL) are at least 1 and inside the buffer.
bool StatusStringsFit(const std::uint8_t* d, std::int64_t size) {
  auto length_at = [&](std::int64_t at) -> std::int64_t {
    if (at + 4 > size) return -1;
    return static_cast<std::int32_t>(std::uint32_t(d[at]) << 24 | std::uint32_t(d[at + 1]) << 16 |
                                     std::uint32_t(d[at + 2]) << 8 | std::uint32_t(d[at + 3]));
  };
  const std::int64_t reason = length_at(17);
  if (reason < 1 || 21 + reason > size) return false;
  const std::int64_t error_at = 21 + reason + 40;
  const std::int64_t error = length_at(error_at);
  return error >= 1 && error_at + 4 + error <= size;
}

void LcmRobotTransport::OnStatus(const lcm::ReceiveBuffer* buffer, const std::string&) {
  // Decoded here rather than by lcm-cpp, after checking the string lengths: Debian's lcm-gen
  // (1.3.1) decodes a negative length with a signed overflow and then throws std::length_error,
  // which must not unwind through liblcm's C dispatch (both found by fuzz/lcm_messages_fuzz.cc).
  // A status that does not decode is ignored.
  if (!StatusStringsFit(static_cast<const std::uint8_t*>(buffer->data), buffer->data_size)) return;
  controller_status_lcmt msg;
  try {
    if (msg.decode(buffer->data, 0, static_cast<int>(buffer->data_size)) < 0) return;
  } catch (const std::exception&) {
    return;
  }
  const controller_status_lcmt* m = &msg;
  ControllerStatus s;
  s.timestamp_us = m->timestamp_us;
  s.mode = m->mode;
  s.reason = m->reason;
  s.planning_rate_hz = m->planning_rate_hz;
  s.iterations = m->iterations;
  s.overruns = m->overruns;
  s.rejected = m->rejected;
  s.phase = m->phase;
  s.phases_completed = m->phases_completed;
  s.last_error = m->last_error;
  events_->OnStatus(s);
}

void SendOperatorCommand(const BridgeConfig& config, OperatorCommand command, double timeout_s) {
  switch (config.transport) {
    case TransportKind::kDds:
      return SendDdsOperatorCommand(config.dds, command, timeout_s);
    case TransportKind::kRos1:
      return SendRos1OperatorCommand(config.ros1, command, timeout_s);
    case TransportKind::kLcm:
      break;
  }
  // LCM: one datagram; nobody acknowledges it.
  CheckBridgeUrl(config.url);
  lcm::LCM bus(config.url);
  if (!bus.good()) throw IoError("cannot open LCM URL '" + config.url + "'");
  controller_command_lcmt msg{};
  msg.command = static_cast<std::int8_t>(command);
  msg.timestamp_us = ToMicros(
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count());
  if (bus.publish(channel::kCommand, &msg) != 0) throw IoError("LCM publish failed");
}

std::unique_ptr<ControllerTransport> MakeControllerTransport(const BridgeConfig& config,
                                                             const mjModel* model) {
  switch (config.transport) {
    case TransportKind::kLcm:
      return std::make_unique<LcmControllerTransport>(config.url, MessageLimits::FromModel(model));
    case TransportKind::kDds:
      return MakeDdsControllerTransport(config, model);
    case TransportKind::kRos1:
      return MakeRos1ControllerTransport(config, model);
  }
  throw ConfigError("field 'bridge.transport': unknown transport");
}

std::unique_ptr<RobotTransport> MakeRobotTransport(const BridgeConfig& config,
                                                   const mjModel* model) {
  switch (config.transport) {
    case TransportKind::kLcm:
      return std::make_unique<LcmRobotTransport>(config.url, MessageLimits::FromModel(model));
    case TransportKind::kDds:
      return MakeDdsRobotTransport(config, model);
    case TransportKind::kRos1:
      return MakeRos1RobotTransport(config, model);
  }
  throw ConfigError("field 'bridge.transport': unknown transport");
}

}  // namespace wbmppi
