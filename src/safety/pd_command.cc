#include "wbmppi/safety/pd_command.h"

#include <cmath>

namespace wbmppi {

bool PdCommand::Finite() const {
  for (const auto* a : {&q_des, &qd_des, &kp, &kd, &tau_ff})
    for (double x : *a)
      if (!std::isfinite(x)) return false;
  return true;
}

bool PdCommand::IsDamping() const {
  for (int j = 0; j < kMaxJoints; ++j)
    if (kp[j] != 0.0 || tau_ff[j] != 0.0) return false;
  return true;
}

PdCommand DampingCommand(double kd) {
  PdCommand c;
  c.kd.fill(kd);
  return c;
}

}  // namespace wbmppi
