#pragma once
/// @file
/// Delay compensation: settings of the loops that run a planner (the `planner.compensation`
/// section of a config), apart from the planner's own (mppi_config.h), which never reads them.

#include "wbmppi/config/fields.h"

namespace wbmppi {

/// Delay compensation (planner.compensation, used by the loops, not the planner): each iteration
/// plans from the state predicted `latency` ahead by rolling the planner model forward under the
/// plan being executed, latency = latency_s + actuation_delay_s (+ the measured state-to-plan
/// latency in real time, when measure_latency); and the plant side sends every command
/// actuation_delay_s early (the plan evaluated that much ahead), so that the control planned for
/// time s reaches the motors at s.
struct CompensationConfig {
  bool enabled = false;
  bool measure_latency = true;     ///< add the running mean of the measured planning latency
  double latency_s = 0;            ///< a given latency [s], 0 .. 0.5
  double actuation_delay_s = 0;    ///< the actuators' known delay [s], 0 .. 0.5
  double latency_smoothing = 0.9;  ///< measured latency: new = s old + (1 - s) sample, [0, 1)
  double max_step_s = 0;           ///< the prediction's longest step [s]; 0: the planner's dt

  /// The latency predicted over without measurement [s] (0 when off).
  double given_ahead_s() const { return enabled ? latency_s + actuation_delay_s : 0.0; }
  /// How early commands are sent [s] (0 when off).
  double command_lead_s() const { return enabled ? actuation_delay_s : 0.0; }
  /// The prediction's step for a planner step of `dt` [s].
  double step_s(double dt) const { return max_step_s > 0 ? max_step_s : dt; }
};

template <class V>
void Visit(V& v, CompensationConfig& c) {
  v.Bool("enabled", c.enabled);
  v.Bool("measure_latency", c.measure_latency);
  v.Double("latency_s", c.latency_s, 0.0, 0.5);
  v.Double("actuation_delay_s", c.actuation_delay_s, 0.0, 0.5);
  v.Double("latency_smoothing", c.latency_smoothing, 0.0, 0.999);
  v.Double("max_step_s", c.max_step_s, 0.0, 0.1);
}

}  // namespace wbmppi
