#include "wbmppi/task/goal_sequence.h"

#include <cmath>

#include "wbmppi/config/config_error.h"

namespace wbmppi {

GoalSequence::GoalSequence(std::vector<GoalPhase> phases) : phases_(std::move(phases)) {
  if (phases_.empty()) throw ConfigError("goal sequence: at least one phase is required");
}

double GoalSequence::Distance(int i, const double* p) const {
  const auto& g = phases_[i].position;
  return std::hypot(p[0] - g[0], p[1] - g[1]);
}

void GoalSequence::Update(const double* trunk_position, double t) {
  for (;;) {
    if (index_ + 1 >= size()) return;
    if (reached_time_ < 0 && Distance(index_, trunk_position) < current().threshold)
      reached_time_ = t;
    if (reached_time_ < 0 || t - reached_time_ < current().dwell_s) return;
    ++index_;
    reached_time_ = -1;
  }
}

}  // namespace wbmppi
