#pragma once
/// @file
/// The outcome of a closed-loop run and its JSON form (summary.json).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wbmppi/eval/success_predicates.h"

namespace wbmppi {

/// Real-time mode only: how the planner kept up with the wall clock.
struct RealtimeStats {
  double achieved_rate_hz = 0;  ///< planning iterations per wall-clock second
  double latency_ms_p50 = 0;    ///< state time -> plan available, median [ms]
  double latency_ms_p99 = 0;
  long overruns = 0;       ///< iterations longer than 1/rate_hz
  long control_steps = 0;  ///< control steps after the first
  /// Of those, the steps with no new plan since the step before (the iteration due to replace it
  /// had not finished): they ran on a plan more than one period old.
  long stale_plan_steps = 0;
  double stale_plan_fraction() const {
    return control_steps > 0 ? static_cast<double>(stale_plan_steps) / control_steps : 0.0;
  }
  double realtime_factor = 0;  ///< plant time / wall time (1 = kept up)
  /// planner.time_budget: iterations that did not run every sample for the deadline, the samples
  /// not run and all there were (0 without a budget).
  long cut_iterations = 0;
  long samples_not_run = 0;
  long samples_planned = 0;
  double samples_not_run_fraction() const {
    return samples_planned > 0 ? static_cast<double>(samples_not_run) / samples_planned : 0.0;
  }
};

/// Estimation error against the plant's truth, sampled at every plant step (runs with an
/// estimator).
struct EstimationStats {
  double position_rms_m = 0;
  double attitude_rms_deg = 0;
  double linear_velocity_rms_mps = 0;
  double angular_velocity_rms_radps = 0;
  double joint_velocity_rms_radps = 0;  ///< per joint
  double position_max_m = 0;
  long rejected_measurements = 0;
  /// The scene's object (a box or a ball) in the estimate against the plant's: position, linear
  /// velocity and (a free object) angular velocity in the world frame. Only with an object.
  bool has_object = false;
  double object_position_rms_m = 0;
  double object_velocity_rms_mps = 0;
  double object_angular_velocity_rms_radps = 0;  ///< 0 for a planar object
};

/// One identified parameter at the end of a run (runs with identify.enabled).
struct IdentifiedValue {
  std::string name;         ///< payload_kg, kp_scale, floor_friction, actuation_delay_s
  bool identified = false;  ///< the motion revealed it (std < identify.identified_ratio x prior's)
  double estimate = 0;
  double std = 0;        ///< the estimate's std
  double prior_std = 0;  ///< the prior range's
  double truth = 0;      ///< the plant's value (plant.perturb, or the model's own)
  double error() const { return estimate - truth; }
};

struct IdentificationStats {
  std::vector<IdentifiedValue> parameters;  ///< the estimated ones, in IdentifiedParameter order
  long windows = 0;
  double step_ms_mean = 0;  ///< the identifier's time per likelihood window [ms]
};

/// What a run achieved; written as summary.json.
struct RunSummary {
  bool success = false;  ///< final goal within success_radius at the end, reached, and no fall
  bool fell = false;
  bool interrupted = false;  ///< stopped by the caller (Ctrl-C) before duration_s
  double sim_time_s = 0;
  std::optional<double> time_to_goal_s;  ///< first time the final goal was within success_radius
  double final_position_error_m = 0;     ///< horizontal distance to the final goal at the end
  double min_root_height_m = 0;  ///< lowest root height [m] (summary.json: min_trunk_height_m)
  double planning_ms_mean = 0;
  double planning_ms_p99 = 0;
  long iterations = 0;
  int threads = 0;
  int rollouts_per_step = 0;  ///< rollouts the planner simulates per control step
  int phases_reached = 0;     ///< index of the last active phase + 1
  int phases_total = 0;
  std::uint64_t seed = 0;
  int waypoints_reached = 0;  ///< phases whose completion condition was met
  int waypoints_total = 0;
  double max_height_m = 0;                ///< highest root position [m]
  std::optional<bool> reached_top;        ///< root reached run.require_height (climbs)
  std::optional<double> box_min_error_m;  ///< closest the box came to its target (box scenes)
  std::optional<double> box_final_error_m;
  /// Synchronous runs: the task's stage cost of the true state every planner dt, summed over the
  /// run; a run stopped by a fall adds its fallen state's stage cost for every remaining stage.
  std::optional<double> closed_loop_cost;
  long plant_warnings = 0;                    ///< MuJoCo warnings raised by the plant's steps
  std::string plant_warning;                  ///< the first one's text ("" if none)
  std::optional<RealtimeStats> realtime;      ///< present for real-time runs
  std::optional<EstimationStats> estimation;  ///< present for runs with the estimator in the loop
  std::optional<IdentificationStats> identification;  ///< present for runs with identify.enabled
  std::vector<PredicateValue> predicates;             ///< success: predicates: each one's outcome
};

/// summary.json text: every field above; time_to_goal_s is null if the goal was never reached.
std::string ToJson(const RunSummary& summary);

/// A few human-readable lines for the terminal.
std::string ToText(const RunSummary& summary);

}  // namespace wbmppi
