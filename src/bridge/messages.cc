#include "wbmppi/bridge/messages.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "wbmppi/config/config_error.h"
#include "wbmppi/safety/tilt_check.h"

namespace wbmppi {

namespace {

template <class T>
bool AllWithin(const T* x, int n, double lo, double hi) {
  for (int i = 0; i < n; ++i)
    if (!(x[i] >= lo && x[i] <= hi)) return false;  // false for NaN too
  return true;
}

template <class T>
bool Joints(const T* q, const MessageLimits& l) {
  for (int j = 0; j < kMessageJoints; ++j)
    if (!(q[j] >= l.q_lo[j] && q[j] <= l.q_hi[j])) return false;
  return true;
}

}  // namespace

void CheckBridgeUrl(const std::string& url) {
  for (const char* scheme : {"udpm://", "memq://", "file://"})
    if (url.rfind(scheme, 0) == 0) return;
  throw ConfigError("field 'bridge.url': '" + url +
                    "' is not an LCM URL (udpm://group:port?ttl=0, memq://, file://)");
}

MessageLimits MessageLimits::FromModel(const mjModel* m, double tolerance_rad) {
  if (m->nu != kMessageJoints)
    throw ConfigError("bridge: the driver messages carry " + std::to_string(kMessageJoints) +
                      " joints; the model has " + std::to_string(m->nu) + " actuators");
  MessageLimits l;
  for (int i = 0; i < kMessageJoints; ++i) {
    const int jnt = m->actuator_trnid[2 * i];
    l.q_lo[i] = (m->jnt_limited[jnt] ? m->jnt_range[2 * jnt] : -M_PI) - tolerance_rad;
    l.q_hi[i] = (m->jnt_limited[jnt] ? m->jnt_range[2 * jnt + 1] : M_PI) + tolerance_rad;
  }
  return l;
}

const char* Check(const pd_tau_targets_lcmt& m, const MessageLimits& l) {
  // q_des must be finite, and inside the joint range wherever it acts (kp > 0).
  if (!AllWithin(m.kp, kMessageJoints, 0.0, l.kp_max)) return "kp";
  for (int j = 0; j < kMessageJoints; ++j) {
    if (!std::isfinite(m.q_des[j])) return "q_des";
    if (m.kp[j] > 0 && !(m.q_des[j] >= l.q_lo[j] && m.q_des[j] <= l.q_hi[j])) return "q_des";
  }
  if (!AllWithin(m.qd_des, kMessageJoints, -l.qd_max, l.qd_max)) return "qd_des";
  if (!AllWithin(m.tau_ff, kMessageJoints, -l.tau_max, l.tau_max)) return "tau_ff";
  if (!AllWithin(m.kd, kMessageJoints, 0.0, l.kd_max)) return "kd";
  if (!AllWithin(m.se_contactState, kMessageFeet, -1.0, 1.0)) return "se_contactState";
  if (m.timestamp_us < 0) return "timestamp_us";
  return nullptr;
}

const char* Check(const leg_control_data_lcmt& m, const MessageLimits& l) {
  if (!Joints(m.q, l)) return "q";
  if (!AllWithin(m.qd, kMessageJoints, -l.qd_max, l.qd_max)) return "qd";
  if (!AllWithin(m.tau_est, kMessageJoints, -l.tau_max, l.tau_max)) return "tau_est";
  if (m.timestamp_us < 0) return "timestamp_us";
  return nullptr;
}

const char* Check(const state_estimator_lcmt& m, const MessageLimits& l) {
  if (!UnitQuat(m.quat, l.quat_norm_tolerance)) return "quat";
  if (!AllWithin(m.omegaBody, 3, -l.omega_max, l.omega_max)) return "omegaBody";
  if (!AllWithin(m.aBody, 3, -l.accel_max, l.accel_max)) return "aBody";
  if (!AllWithin(m.contact_estimate, kMessageFeet, 0.0, 1.0)) return "contact_estimate";
  if (m.timestamp_us < 0) return "timestamp_us";
  return nullptr;
}

const char* Check(const mocap_pose_lcmt& m, const MessageLimits& l) {
  if (!AllWithin(m.position, 3, -l.position_max, l.position_max)) return "position";
  if (!UnitQuat(m.quat, l.quat_norm_tolerance)) return "quat";
  if (m.box_valid != 0 && m.box_valid != 1) return "box_valid";
  if (m.box_valid && !AllWithin(m.box_position, 3, -l.position_max, l.position_max))
    return "box_position";
  if (m.timestamp_us < 0) return "timestamp_us";
  return nullptr;
}

const char* Check(const controller_command_lcmt& m) {
  if (m.command < 1 || m.command > 3) return "command";
  return nullptr;
}

void ToMessage(const PdCommand& c, std::int64_t timestamp_us, std::int64_t id,
               pd_tau_targets_lcmt* out) {
  for (int j = 0; j < kMessageJoints; ++j) {
    out->q_des[j] = c.q_des[j];
    out->qd_des[j] = c.qd_des[j];
    out->tau_ff[j] = c.tau_ff[j];
    out->kp[j] = c.kp[j];
    out->kd[j] = c.kd[j];
  }
  for (double& x : out->se_contactState) x = 0;
  out->timestamp_us = timestamp_us;
  out->id = id;
  out->robot_id = 0;
}

PdCommand FromMessage(const pd_tau_targets_lcmt& m) {
  PdCommand c;
  for (int j = 0; j < kMessageJoints; ++j) {
    c.q_des[j] = m.q_des[j];
    c.qd_des[j] = m.qd_des[j];
    c.tau_ff[j] = m.tau_ff[j];
    c.kp[j] = m.kp[j];
    c.kd[j] = m.kd[j];
  }
  return c;
}

void RollPitchYaw(const double* quat, float rpy[3]) {
  double roll = 0, pitch = 0;
  RollPitch(quat, &roll, &pitch);
  const double w = quat[0], x = quat[1], y = quat[2], z = quat[3];
  rpy[0] = static_cast<float>(roll);
  rpy[1] = static_cast<float>(pitch);
  rpy[2] = static_cast<float>(std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)));
}

void ToMessages(const SensorSample& s, const double* tau_est, const double* imu_quat,
                std::int64_t id, leg_control_data_lcmt* leg, state_estimator_lcmt* imu,
                mocap_pose_lcmt* mocap) {
  const std::int64_t t = ToMicros(s.time);
  *leg = leg_control_data_lcmt{};
  for (int j = 0; j < kMessageJoints; ++j) {
    leg->q[j] = static_cast<float>(s.q[j]);
    leg->qd[j] = static_cast<float>(s.qd[j]);
    leg->tau_est[j] = static_cast<float>(tau_est[j]);
  }
  leg->timestamp_us = t;
  leg->id = id;
  *imu = state_estimator_lcmt{};
  for (int i = 0; i < 4; ++i) imu->quat[i] = static_cast<float>(imu_quat[i]);
  RollPitchYaw(imu_quat, imu->rpy);
  for (int i = 0; i < 3; ++i) {
    imu->omegaBody[i] = static_cast<float>(s.gyro[i]);
    imu->aBody[i] = static_cast<float>(s.accel[i]);
  }
  for (int f = 0; f < kMessageFeet; ++f) imu->contact_estimate[f] = s.contact[f] ? 1.0f : 0.0f;
  imu->timestamp_us = t;
  imu->id = id;
  *mocap = mocap_pose_lcmt{};
  mocap->timestamp_us = t;
  for (int i = 0; i < 3; ++i) mocap->position[i] = s.mocap_position[i];
  for (int i = 0; i < 4; ++i) mocap->quat[i] = s.mocap_quat[i];
  mocap->box_valid = 1;
  for (int i = 0; i < 3; ++i) mocap->box_position[i] = s.box_position[i];
}

void FromMessage(const leg_control_data_lcmt& m, SensorSample* s) {
  s->time = m.timestamp_us * 1e-6;
  for (int j = 0; j < kMessageJoints; ++j) {
    s->q[j] = m.q[j];
    s->qd[j] = m.qd[j];
  }
}

void FromMessage(const state_estimator_lcmt& m, SensorSample* s) {
  for (int i = 0; i < 3; ++i) {
    s->gyro[i] = m.omegaBody[i];
    s->accel[i] = m.aBody[i];
  }
  for (int f = 0; f < kMessageFeet; ++f) s->contact[f] = m.contact_estimate[f] > 0.5f;
}

void FromMessage(const mocap_pose_lcmt& m, SensorSample* s) {
  s->mocap = true;
  for (int i = 0; i < 3; ++i) s->mocap_position[i] = m.position[i];
  for (int i = 0; i < 4; ++i) s->mocap_quat[i] = m.quat[i];
  if (m.box_valid)
    for (int i = 0; i < 3; ++i) s->box_position[i] = m.box_position[i];
}

}  // namespace wbmppi
