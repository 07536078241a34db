#pragma once
/// @file
/// The simulated robot node: the plant behind the robot side of the Go1 LCM messages. It applies
/// pd_plustau_targets with the robot's own safety (validation, joint-limit clamp, torque limit,
/// command watchdog -> damping) and publishes encoders, IMU and mocap every plant step.

#include <atomic>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "wbmppi/config/run_config.h"
#include "wbmppi/eval/run_log.h"
#include "wbmppi/eval/run_summary.h"
#include "wbmppi/loop/sync_runner.h"

namespace wbmppi {

/// What the robot side saw, for robot.json.
struct RobotReport {
  long targets_received = 0;  ///< valid targets
  long targets_rejected = 0;  ///< failed validation (never applied)
  /// targets_rejected by what was wrong ("lowcmd.crc", "lowcmd: a second publisher", ...)
  std::map<std::string, long> rejected_by;
  long steps = 0;                ///< plant steps run
  long damping_steps = 0;        ///< plant steps in damping (watchdog or damping command)
  long steps_kp_after_trip = 0;  ///< plant steps with kp > 0 after the watchdog tripped (must be 0)
  std::optional<double> watchdog_trip_s;  ///< plant time the command watchdog tripped
  std::optional<double> last_target_s;    ///< plant time of the last valid targets before the trip
  /// The watchdog's own clock (the node's wall clock since the start, s): the last feed before
  /// the trip, the check that tripped, and the check before it. The watchdog trips at the first
  /// check more than its timeout after the feed, however late the plant thread runs.
  std::optional<double> trip_feed_wall_s, trip_wall_s, check_before_trip_wall_s;
  std::optional<double> first_damping_command_s;  ///< first valid targets with kp 0 everywhere
  long stiff_after_damping = 0;                   ///< valid targets with kp > 0 received after that
  long states_sent = 0, states_dropped = 0;
  long corrupted_leg = 0, corrupted_imu = 0, corrupted_mocap = 0;  ///< fault injection
  bool no_controller = false;  ///< wait_for_controller timed out
  /// bridge.lock_step: states sent again for want of a reply (while waiting for the controller's
  /// first targets too), and the plant time the robot gave up
  /// waiting (lock_step_timeout_s) and went on on the wall clock (null: it never did).
  long states_resent = 0;
  std::optional<double> lock_step_given_up_s;
};

std::string ToJson(const RobotReport& report);

class SimRobotNode {
 public:
  /// Builds the plant of `config` and opens the LCM URL. Throws ConfigError.
  explicit SimRobotNode(const RunConfig& config);
  ~SimRobotNode();

  /// Runs run.duration_s of plant time on the wall clock (after the controller's first targets,
  /// if bridge.robot.wait_for_controller), scoring the run like `wbmppi run`. With
  /// bridge.lock_step each step waits for the targets answering the previous state instead.
  RunSummary Run(RunLog* log, const ProgressFn& progress, const std::atomic<bool>* stop,
                 RobotReport* report);

  const mjModel* plant_model() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wbmppi
