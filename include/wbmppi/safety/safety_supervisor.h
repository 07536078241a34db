#pragma once
/// @file
/// The controller's safety mode machine: waiting, running, hold, damping, stopped.

#include <vector>

#include "wbmppi/config/fields.h"

namespace wbmppi {

enum class SafetyMode { kWaiting = 0, kRunning = 1, kHold = 2, kDamping = 3, kStopped = 4 };
const char* ModeName(SafetyMode mode);

struct SafetyConfig {
  double state_timeout_s = 0.05;   ///< no valid state for longer -> hold
  double hold_s = 1.0;             ///< hold longer than this -> damping (latched)
  double tilt_max_rad = 0.5;       ///< |roll| or |pitch| at least this -> damping (latched)
  double damping_kd = 3.0;         ///< kd of damping mode [N m s/rad]
  double joint_margin_rad = 0.02;  ///< joint targets kept this far inside the limits
  double torque_fraction = 1.0;    ///< torque limit = this x the actuator's force range
  double power_max_w = 200.0;      ///< per-joint mechanical power limit [W] (0 = none)
};

template <class V>
void Visit(V& v, SafetyConfig& c) {
  v.Double("state_timeout_s", c.state_timeout_s, 1e-3, 10.0);
  v.Double("hold_s", c.hold_s, 0.0, 60.0);
  v.Double("tilt_max_rad", c.tilt_max_rad, 0.05, 1.57);
  v.Double("damping_kd", c.damping_kd, 0.0, 20.0);
  v.Double("joint_margin_rad", c.joint_margin_rad, 0.0, 0.3);
  v.Double("torque_fraction", c.torque_fraction, 0.01, 1.0);
  v.Double("power_max_w", c.power_max_w, 0.0, 10000.0);
}

/// One mode change, with the controller clock time [s] and a static reason string.
struct SafetyTransition {
  double time = 0;
  SafetyMode from = SafetyMode::kWaiting, to = SafetyMode::kWaiting;
  const char* reason = "";
};

/// Rules, checked once per control step:
/// - waiting -> running at the first fresh, upright state;
/// - running -> hold when the state is stale (the last targets are held);
/// - hold -> running when the state is fresh again; hold -> damping after hold_s;
/// - any mode but stopped -> damping when tilted or on a damp request; damping is latched: only a
///   resume request (with a fresh, upright state) returns to running;
/// - stop request -> stopped (terminal; the node publishes damping and exits).
/// Allocation-free after construction (the transition list has a fixed capacity; later transitions
/// are counted, not stored).
class SafetySupervisor {
 public:
  explicit SafetySupervisor(const SafetyConfig& config);

  /// @param now controller clock [s]; @param state_stale no valid state within state_timeout_s;
  /// @param have_state a valid state has arrived at least once; @param tilted the tilt check.
  SafetyMode Update(double now, bool have_state, bool state_stale, bool tilted);
  void RequestDamp(double now);
  void RequestResume() { resume_requested_ = true; }
  void RequestStop(double now);

  SafetyMode mode() const { return mode_; }
  const std::vector<SafetyTransition>& transitions() const { return transitions_; }
  long transition_count() const { return transition_count_; }

 private:
  void Enter(double now, SafetyMode to, const char* reason);
  SafetyConfig config_;
  SafetyMode mode_ = SafetyMode::kWaiting;
  double hold_since_ = 0;
  bool resume_requested_ = false;
  std::vector<SafetyTransition> transitions_;
  long transition_count_ = 0;
};

}  // namespace wbmppi
