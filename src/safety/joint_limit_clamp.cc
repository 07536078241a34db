#include "wbmppi/safety/joint_limit_clamp.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "wbmppi/config/config_error.h"

namespace wbmppi {

JointLimitClamp::JointLimitClamp(const std::vector<double>& lower, const std::vector<double>& upper,
                                 double margin_rad) {
  if (!(margin_rad >= 0)) throw ConfigError("field 'bridge.safety.joint_margin_rad' must be >= 0");
  joints_ = static_cast<int>(lower.size());
  if (joints_ < 1 || joints_ > kMaxJoints || upper.size() != lower.size())
    throw ConfigError("joint limit clamp: " + std::to_string(lower.size()) + " lower and " +
                      std::to_string(upper.size()) + " upper limits; allowed 1.." +
                      std::to_string(kMaxJoints) + " of each, as many upper as lower");
  for (int j = 0; j < joints_; ++j) {
    lo_[j] = lower[j] + margin_rad;
    hi_[j] = upper[j] - margin_rad;
    if (!(lo_[j] < hi_[j]))
      throw ConfigError("field 'bridge.safety.joint_margin_rad': joint " + std::to_string(j) +
                        ": margin " + std::to_string(margin_rad) + " rad leaves no range in [" +
                        std::to_string(lower[j]) + ", " + std::to_string(upper[j]) + "]");
  }
}

JointLimitClamp JointLimitClamp::FromModel(const mjModel* m, double margin_rad) {
  std::vector<double> lo(m->nu), hi(m->nu);
  for (int i = 0; i < m->nu; ++i) {
    const int jnt = m->actuator_trnid[2 * i];
    if (!m->jnt_limited[jnt])
      throw ConfigError("joint limit clamp: actuator " + std::to_string(i) +
                        "'s joint has no range");
    lo[i] = m->jnt_range[2 * jnt];
    hi[i] = m->jnt_range[2 * jnt + 1];
  }
  return JointLimitClamp(lo, hi, margin_rad);
}

int JointLimitClamp::Apply(PdCommand* c) const {
  int n = 0;
  for (int j = 0; j < joints_; ++j) {
    const double q = std::clamp(c->q_des[j], lo_[j], hi_[j]);
    if (q != c->q_des[j]) {
      c->q_des[j] = q;
      ++n;
    }
  }
  return n;
}

}  // namespace wbmppi
