#include "wbmppi/eval/run_monitor.h"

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

RunMonitor::RunMonitor(const RunSettings& settings, const ScoringTargets& targets,
                       std::uint64_t seed, const RobotStateView& state)
    : settings_(settings),
      goal_(targets.final_goal),
      box_target_(targets.box_target),
      start_time_(state.time()) {
  summary_.phases_total = targets.phases;
  summary_.waypoints_total = summary_.phases_total;
  summary_.min_root_height_m = state.root_height();
  summary_.max_height_m = state.root_height();
  summary_.seed = seed;
  if (settings_.require_height > 0) summary_.reached_top = false;
  planning_ms_.reserve(1 << 16);
  if (settings_.success == SuccessMode::kPredicates)
    predicates_.emplace(state.model(), settings_.predicates,
                        state.robot().floating() ? state.robot().root_body : -1);
}

bool RunMonitor::Update(const RobotStateView& state, int phase_index, int phases_completed) {
  RunSummary& s = summary_;
  ++s.iterations;
  s.sim_time_s = state.time() - start_time_;
  const double* p = state.root_position();
  s.final_position_error_m = std::hypot(p[0] - goal_[0], p[1] - goal_[1]);
  s.min_root_height_m = std::min(s.min_root_height_m, state.root_height());
  s.max_height_m = std::max(s.max_height_m, state.root_height());
  if (s.reached_top && state.root_height() >= settings_.require_height) s.reached_top = true;
  if (settings_.success == SuccessMode::kBox) {
    // Box tasks: the goal is the box's target; time and error refer to the box.
    if (const double* b = state.box_position()) {
      s.final_position_error_m = std::hypot(b[0] - box_target_[0], b[1] - box_target_[1]);
      if (!s.time_to_goal_s && s.final_position_error_m <= settings_.box_radius)
        s.time_to_goal_s = s.sim_time_s;
    }
  } else if (settings_.success == SuccessMode::kAllPhases) {
    // Waypoint loops end where they start: the time counts to the last waypoint being reached.
    if (!s.time_to_goal_s && phases_completed >= s.waypoints_total) s.time_to_goal_s = s.sim_time_s;
  } else if (settings_.success == SuccessMode::kFinalGoal && !s.time_to_goal_s &&
             s.final_position_error_m <= settings_.success_radius) {
    s.time_to_goal_s = s.sim_time_s;
  }
  s.phases_reached = phase_index + 1;
  s.waypoints_reached = std::max(s.waypoints_reached, phases_completed);
  if (const double* b = state.box_position()) {
    const double e = std::hypot(b[0] - box_target_[0], b[1] - box_target_[1]);
    s.box_final_error_m = e;
    s.box_min_error_m = std::min(s.box_min_error_m.value_or(e), e);
  }
  plant_warnings_ = state.warnings();
  plant_warning_ = state.first_warning();
  // A base welded to the world cannot fall.
  if (state.robot().floating() &&
      (state.root_height() < settings_.fall_height || state.root_upright() < settings_.min_upright))
    s.fell = true;
  if (predicates_) {
    // The task's own rule: time to goal is the first step at which every predicate is met; the
    // error is the first within predicate's distance.
    predicates_->Update(state.model(), state.data(), s.sim_time_s, phases_completed, s.fell);
    if (!s.time_to_goal_s && predicates_->AllMet()) s.time_to_goal_s = s.sim_time_s;
    if (predicates_->within_error() >= 0) s.final_position_error_m = predicates_->within_error();
  }
  return s.fell;
}

bool RunMonitor::GoalMet() const {
  const RunSummary& s = summary_;
  switch (settings_.success) {
    case SuccessMode::kFinalGoal:
      return s.time_to_goal_s.has_value() && s.final_position_error_m <= settings_.success_radius;
    case SuccessMode::kAllPhases:
      return s.waypoints_reached == s.waypoints_total;
    case SuccessMode::kBox:
      return s.box_min_error_m && *s.box_min_error_m <= settings_.box_radius;
    case SuccessMode::kPredicates:
      return predicates_->AllMet();
  }
  return false;
}

bool RunMonitor::Done() const {
  return settings_.stop_on_success && settings_.success != SuccessMode::kFinalGoal && GoalMet() &&
         summary_.reached_top.value_or(true);
}

RunSummary RunMonitor::Finish() {
  RunSummary& s = summary_;
  double sum = 0;
  for (double v : planning_ms_) sum += v;
  s.planning_ms_mean = planning_ms_.empty() ? 0 : sum / planning_ms_.size();
  s.planning_ms_p99 = Percentile(planning_ms_, 0.99);
  s.success = GoalMet() && !s.fell && !s.interrupted && s.reached_top.value_or(true);
  s.plant_warnings = plant_warnings_;
  s.plant_warning = plant_warning_;
  if (predicates_) s.predicates = predicates_->Values();
  return s;
}

}  // namespace wbmppi
