#pragma once
/// @file
/// Success and failure checks of a run, updated once per control step.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wbmppi/eval/run_settings.h"
#include "wbmppi/eval/run_summary.h"
#include "wbmppi/eval/success_predicates.h"
#include "wbmppi/robot/robot_state_view.h"
#include "wbmppi/task/task_program.h"

namespace wbmppi {

/// Scores a run against RunSettings: time to the final goal, final error, waypoints, box error,
/// height, falls, planning times.
class RunMonitor {
 public:
  /// @param settings success and fall rules. @param targets the task's goal, box target and phase
  /// count. @param seed the planner seed (reported). @param state the robot's initial state (the
  /// plant's, or a controller's estimate).
  /// With success: predicates, throws ConfigError for a predicate the plant's model cannot
  /// evaluate (SuccessPredicates).
  RunMonitor(const RunSettings& settings, const ScoringTargets& targets, std::uint64_t seed,
             const RobotStateView& state);

  /// Records the robot's state after a control step; returns true if the robot has fallen.
  /// @param phases_completed phases whose completion condition has been met so far.
  bool Update(const RobotStateView& state, int phase_index, int phases_completed);
  /// Moves the final goal (x, y) [m] scored from now on (a navigation goal moved the task's).
  void set_final_goal(const std::array<double, 2>& goal) { goal_ = goal; }
  void AddPlanningTime(double ms) { planning_ms_.push_back(ms); }

  const RunSummary& summary() const { return summary_; }
  RunSummary& summary() { return summary_; }
  /// True once the success condition is met, for box and all-phases modes with stop_on_success.
  bool Done() const;
  /// Completes the planning statistics and the success flag.
  RunSummary Finish();

 private:
  RunSettings settings_;
  std::array<double, 2> goal_{};
  std::array<double, 2> box_target_{};
  double start_time_ = 0;
  std::vector<double> planning_ms_;
  bool GoalMet() const;
  std::optional<SuccessPredicates> predicates_;  // success: predicates
  RunSummary summary_;
  long plant_warnings_ = 0;
  std::string plant_warning_;
};

/// The p-quantile (0..1, nearest rank) of v; 0 for an empty vector.
double Percentile(std::vector<double> v, double p);

}  // namespace wbmppi
