#include "wbmppi/estimation/sensors.h"

#include <cmath>

namespace wbmppi {

SimulatedSensors::SimulatedSensors(const mjModel*, const SensorConfig& config,
                                   const RobotDescription& robot)
    : config_(config), noise_(config.seed, 0, 0), layout_(robot) {
  robot.RequireFloating("estimator.sensors", "the mocap and IMU simulation");
}

void SimulatedSensors::Sample(const mjModel* m, const mjData* d, SensorSample* out) {
  const SensorConfig& c = config_;
  const double* p = d->qpos + layout_.root_qpos;
  const double* v = d->qvel + layout_.root_dof;
  out->time = d->time;
  // Pose history for latency.
  auto& h = history_[steps_ % kHistory];
  for (int i = 0; i < 7; ++i) h[i] = p[i];
  for (int i = 0; i < 3; ++i)
    h[7 + i] = i < layout_.object_coords ? d->qpos[layout_.object_qpos + i] : 0.0;
  const long lag = std::min<long>(kHistory - 1, std::lround(c.mocap_latency_s / m->opt.timestep));
  const auto& old = history_[(steps_ - std::min(lag, steps_)) % kHistory];
  ++steps_;

  const bool dropped = c.mocap_dropout_start_s >= 0 && d->time >= c.mocap_dropout_start_s &&
                       d->time < c.mocap_dropout_start_s + c.mocap_dropout_s;
  out->mocap = false;
  if (d->time >= next_mocap_ - 1e-9) {
    next_mocap_ += 1.0 / c.mocap_rate_hz;
    if (!dropped) {
      out->mocap = true;
      for (int i = 0; i < 3; ++i)
        out->mocap_position[i] = old[i] + c.mocap_position_noise * noise_.Normal();
      for (int i = 0; i < 3; ++i)
        out->box_position[i] = old[7 + i] + c.mocap_position_noise * noise_.Normal();
      double dq[3] = {c.mocap_attitude_noise * noise_.Normal(),
                      c.mocap_attitude_noise * noise_.Normal(),
                      c.mocap_attitude_noise * noise_.Normal()};
      double qtrue[4] = {old[3], old[4], old[5], old[6]};
      double q[4];
      mju_copy4(q, qtrue);
      mju_quatIntegrate(q, dq, 1.0);
      for (int i = 0; i < 4; ++i) out->mocap_quat[i] = q[i];
    }
  }
  // IMU: gyro = body angular velocity (MuJoCo's free-joint angular velocity is in the body frame).
  for (int i = 0; i < 3; ++i)
    out->gyro[i] = v[3 + i] + c.gyro_bias[i] + c.gyro_noise * noise_.Normal();
  // Accelerometer: specific force R^T (a - g), a from the change of world velocity over one step.
  double a[3] = {0, 0, 0};
  if (have_last_)
    for (int i = 0; i < 3; ++i) a[i] = (v[i] - last_velocity_[i]) / m->opt.timestep;
  for (int i = 0; i < 3; ++i) last_velocity_[i] = v[i];
  have_last_ = true;
  a[2] -= m->opt.gravity[2];
  double qinv[4] = {p[3], -p[4], -p[5], -p[6]};
  double ab[3];
  mju_rotVecQuat(ab, a, qinv);
  for (int i = 0; i < 3; ++i)
    out->accel[i] = ab[i] + c.accel_bias[i] + c.accel_noise * noise_.Normal();
  for (int i = 0; i < layout_.joints(); ++i) {
    double q = d->qpos[layout_.joint_qpos[i]] + c.encoder_noise * noise_.Normal();
    if (c.encoder_resolution > 0) q = c.encoder_resolution * std::round(q / c.encoder_resolution);
    out->q[i] = q;
    out->qd[i] = d->qvel[layout_.joint_dof[i]] + c.encoder_velocity_noise * noise_.Normal();
  }
  out->contact.fill(false);
  for (int k = 0; k < d->ncon; ++k)
    for (int f = 0; f < layout_.feet(); ++f)
      if (d->contact[k].geom1 == layout_.legs[f].foot_geom ||
          d->contact[k].geom2 == layout_.legs[f].foot_geom)
        out->contact[f] = true;
}

}  // namespace wbmppi
