#include "wbmppi/safety/torque_limit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "wbmppi/config/config_error.h"

namespace wbmppi {

TorqueLimit::TorqueLimit(const std::vector<double>& tau_max, double power_max_w)
    : joints_(static_cast<int>(tau_max.size())), power_max_(power_max_w) {
  if (joints_ < 1 || joints_ > kMaxJoints)
    throw ConfigError("torque limit: " + std::to_string(joints_) + " joints; allowed 1.." +
                      std::to_string(kMaxJoints));
  for (int j = 0; j < joints_; ++j) {
    if (!(tau_max[j] > 0))
      throw ConfigError("torque limit of joint " + std::to_string(j) + " must be > 0");
    tau_max_[j] = tau_max[j];
  }
}

TorqueLimit TorqueLimit::FromModel(const mjModel* m, double fraction, double power_max_w) {
  if (!(fraction > 0 && fraction <= 1))
    throw ConfigError("field 'bridge.safety.torque_fraction' must be in (0, 1]");
  std::vector<double> tau(m->nu);
  for (int i = 0; i < m->nu; ++i) {
    if (!m->actuator_forcelimited[i])
      throw ConfigError("torque limit: actuator " + std::to_string(i) + " has no force range");
    // The force range bounds the actuator's force; the joint feels gear times it.
    tau[i] = fraction * std::abs(m->actuator_gear[6 * i]) *
             std::min(-m->actuator_forcerange[2 * i], m->actuator_forcerange[2 * i + 1]);
  }
  return TorqueLimit(tau, power_max_w);
}

double TorqueLimit::Bound(int j, double tau, double qd) const {
  double bound = tau_max_[j];
  if (power_max_ > 0 && tau * qd > 0) bound = std::min(bound, power_max_ / std::abs(qd));
  return bound;
}

int TorqueLimit::Apply(PdCommand* c, const double* q, const double* qd) const {
  int n = 0;
  for (int j = 0; j < joints_; ++j) {
    const double tau = c->Torque(j, q[j], qd[j]);
    const double bound = Bound(j, tau, qd[j]);
    if (std::abs(tau) <= bound) continue;
    const double target = std::copysign(bound, tau);
    const double rest = c->kd[j] * (c->qd_des[j] - qd[j]) + c->tau_ff[j];
    if (c->kp[j] > 0)
      c->q_des[j] = q[j] + (target - rest) / c->kp[j];
    else
      c->tau_ff[j] = target - c->kd[j] * (c->qd_des[j] - qd[j]);
    ++n;
  }
  return n;
}

}  // namespace wbmppi
