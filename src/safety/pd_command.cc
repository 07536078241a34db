#include "wbmppi/safety/pd_command.h"

namespace wbmppi {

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
