#pragma once
/// @file
/// The controller node: robot state and mocap in over LCM -> state estimator -> real-time MPPI ->
/// safety layer -> joint PD targets out. Knows nothing of the plant.

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wbmppi/config/run_config.h"
#include "wbmppi/eval/run_log.h"
#include "wbmppi/eval/run_summary.h"
#include "wbmppi/safety/safety_supervisor.h"

namespace wbmppi {

/// What a controller run did, for controller.json.
struct ControllerReport {
  SafetyMode final_mode = SafetyMode::kWaiting;
  std::vector<SafetyTransition> transitions;
  long states_received = 0;  ///< valid leg_control_data messages
  long imu_received = 0;     ///< valid state_estimator_data messages
  long mocap_received = 0;   ///< valid mocap messages
  long rejected_leg = 0, rejected_imu = 0, rejected_mocap = 0, rejected_command = 0;
  long targets_published = 0;
  long estimates_published = 0;  ///< root poses sent (bridge.controller.estimate_rate_hz)
  long plans_published = 0;      ///< root paths sent (bridge.controller.plan_rate_hz; ROS 1)
  long goals_received = 0;       ///< valid goals from the transport (DDS, ROS 1)
  long targets_corrupted = 0;    ///< fault injection (bridge.controller.corrupt_every)
  long joints_clamped = 0;       ///< joint-limit clamp activations (joint x message)
  long torques_limited = 0;      ///< torque/power limit activations (joint x message)
  long iterations = 0;
  long overruns = 0;            ///< planning iterations that ended after the next period began
  double planning_rate_hz = 0;  ///< iterations / time spent running
  double wall_s = 0;
  bool interrupted = false;
  std::string last_error;
  /// identify.enabled: the online identifier's final estimate (truth unknown here: NaN).
  std::vector<IdentifiedValue> identified;
  /// The run scored on the controller's estimate, from the first one on (as `wbmppi run` scores
  /// the plant: time to goal, final error, height, falls, planning times; the closed-loop cost
  /// of the estimate in lock step only); empty if no estimate came.
  std::optional<RunSummary> summary;

  long rejected() const { return rejected_leg + rejected_imu + rejected_mocap + rejected_command; }
};

std::string ToJson(const ControllerReport& report);

/// Runs until a stop command, *stop, or bridge.controller.duration_s of wall time.
class ControllerNode {
 public:
  /// Loads the planner side of `config`; opens the LCM URL. Throws ConfigError.
  explicit ControllerNode(const RunConfig& config);
  ~ControllerNode();

  /// @param transitions_csv if not empty, each mode change is appended (flushed) to this file.
  /// @param log if given, a row per control period of the robot's time from the first estimate
  /// on: the estimate (as qpos, qvel), the phase and goal, and the targets sent (as ctrl).
  ControllerReport Run(const std::atomic<bool>* stop, const std::string& transitions_csv = "",
                       RunLog* log = nullptr);
  /// The planner's model: the layout of the estimate the log holds.
  const mjModel* model() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wbmppi
