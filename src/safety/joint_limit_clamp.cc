#include "wbmppi/safety/joint_limit_clamp.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace wbmppi {

JointLimitClamp::JointLimitClamp(const std::array<double, 12>& lower,
                                 const std::array<double, 12>& upper, double margin_rad) {
  if (!(margin_rad >= 0)) throw std::invalid_argument("joint limit margin must be >= 0");
  for (int j = 0; j < 12; ++j) {
    lo_[j] = lower[j] + margin_rad;
    hi_[j] = upper[j] - margin_rad;
    if (!(lo_[j] < hi_[j]))
      throw std::invalid_argument("joint " + std::to_string(j) + ": margin " +
                                  std::to_string(margin_rad) + " rad leaves no range in [" +
                                  std::to_string(lower[j]) + ", " + std::to_string(upper[j]) + "]");
  }
}

JointLimitClamp JointLimitClamp::FromModel(const mjModel* m, double margin_rad) {
  if (m->nu != 12) throw std::invalid_argument("joint limit clamp: 12 actuators expected");
  std::array<double, 12> lo{}, hi{};
  for (int i = 0; i < 12; ++i) {
    const int jnt = m->actuator_trnid[2 * i];
    if (!m->jnt_limited[jnt])
      throw std::invalid_argument("joint limit clamp: actuator " + std::to_string(i) +
                                  "'s joint has no range");
    lo[i] = m->jnt_range[2 * jnt];
    hi[i] = m->jnt_range[2 * jnt + 1];
  }
  return JointLimitClamp(lo, hi, margin_rad);
}

int JointLimitClamp::Apply(PdCommand* c) const {
  int n = 0;
  for (int j = 0; j < 12; ++j) {
    const double q = std::clamp(c->q_des[j], lo_[j], hi_[j]);
    if (q != c->q_des[j]) {
      c->q_des[j] = q;
      ++n;
    }
  }
  return n;
}

}  // namespace wbmppi
