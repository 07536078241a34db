#include "wbmppi/safety/torque_limit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace wbmppi {

TorqueLimit::TorqueLimit(const std::array<double, 12>& tau_max, double power_max_w)
    : tau_max_(tau_max), power_max_(power_max_w) {
  for (int j = 0; j < 12; ++j)
    if (!(tau_max[j] > 0))
      throw std::invalid_argument("torque limit of joint " + std::to_string(j) + " must be > 0");
}

TorqueLimit TorqueLimit::FromModel(const mjModel* m, double fraction, double power_max_w) {
  if (m->nu != 12) throw std::invalid_argument("torque limit: 12 actuators expected");
  std::array<double, 12> tau{};
  for (int i = 0; i < 12; ++i) {
    if (!m->actuator_forcelimited[i])
      throw std::invalid_argument("torque limit: actuator " + std::to_string(i) +
                                  " has no force range");
    tau[i] = fraction * std::min(-m->actuator_forcerange[2 * i], m->actuator_forcerange[2 * i + 1]);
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
  for (int j = 0; j < 12; ++j) {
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
