#include "wbmppi/sim/run_monitor.h"

#include <algorithm>
#include <cmath>

namespace wbmppi {

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double rank = std::ceil(p * static_cast<double>(v.size()));
  const std::size_t i = rank < 1 ? 0 : static_cast<std::size_t>(rank) - 1;
  return v[std::min(i, v.size() - 1)];
}

RunMonitor::RunMonitor(const RunSettings& settings, const std::vector<double>& final_goal,
                       int phases, const MujocoPlant& plant)
    : settings_(settings), goal_(final_goal), start_time_(plant.time()) {
  summary_.phases_total = phases;
  summary_.min_trunk_height_m = plant.trunk_height();
  planning_ms_.reserve(1 << 16);
}

bool RunMonitor::Update(const MujocoPlant& plant, int phase_index) {
  RunSummary& s = summary_;
  ++s.iterations;
  s.sim_time_s = plant.time() - start_time_;
  const double* p = plant.trunk_position();
  s.final_position_error_m = std::hypot(p[0] - goal_[0], p[1] - goal_[1]);
  s.min_trunk_height_m = std::min(s.min_trunk_height_m, plant.trunk_height());
  if (!s.time_to_goal_s && s.final_position_error_m <= settings_.success_radius)
    s.time_to_goal_s = s.sim_time_s;
  s.phases_reached = phase_index + 1;
  if (plant.trunk_height() < settings_.fall_height || plant.trunk_upright() < settings_.min_upright)
    s.fell = true;
  return s.fell;
}

RunSummary RunMonitor::Finish() {
  RunSummary& s = summary_;
  double sum = 0;
  for (double v : planning_ms_) sum += v;
  s.planning_ms_mean = planning_ms_.empty() ? 0 : sum / planning_ms_.size();
  s.planning_ms_p99 = Percentile(planning_ms_, 0.99);
  s.success = !s.fell && !s.interrupted && s.time_to_goal_s.has_value() &&
              s.final_position_error_m <= settings_.success_radius;
  return s;
}

}  // namespace wbmppi
