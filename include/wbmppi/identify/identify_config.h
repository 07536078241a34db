#pragma once
/// @file
/// The identify section: which model parameters the online identifier estimates, their prior
/// ranges, and its fit's window, noise and forgetting (docs/IDENTIFICATION.md).

#include <utility>
#include <vector>

#include "wbmppi/config/fields.h"

namespace wbmppi {

/// The parameters, in this order everywhere (logs, summary, the estimate's arrays).
enum class IdentifiedParameter {
  kPayload = 0,
  kKpScale = 1,
  kFloorFriction = 2,
  kDelay = 3,
  kPayloadX = 4,  ///< the payload's x in the root body's frame
  kPayloadY = 5,  ///< ... its y
};
inline constexpr int kIdentifiedParameters = 6;
/// Their names in logs, summary.json and errors: payload_kg, kp_scale, floor_friction,
/// actuation_delay_s, payload_x_m, payload_y_m.
const char* IdentifiedParameterName(int p);

struct IdentifyConfig {
  bool enabled = false;
  /// Plant steps per window, 1 .. 50: the model predicts the velocities at the window's end from
  /// the measured state at its start under the commands sent, at the estimate and at each
  /// parameter nudged (their finite differences), and the estimate takes a Gauss-Newton step.
  int window_steps = 5;
  /// The std of a window's predicted-velocity error per dof [m/s, rad/s], (0, 10]: the measurement
  /// and model error the fit allows (it scales the reported std, not the estimate's speed).
  double velocity_noise = 0.05;
  /// Each informative window first multiplies the information the earlier windows gave by this,
  /// (0, 1]: 1 remembers everything, 0.99 forgets with a time constant of 100 windows (1 s at 5
  /// steps of 2 ms), so a parameter that changes is followed. A window that informs less (its
  /// information over the prior ranges' variances below 1: a robot standing still) forgets that
  /// much less.
  double forgetting = 0.99;
  /// The prior's weight: the nominal value with this fraction of the information of a uniform
  /// prior over the range, (0, 1] (small: the motion, not the prior, decides).
  double prior_weight = 0.01;
  /// A parameter is identified while its std is below this fraction of its prior's (a uniform
  /// range's std, range / sqrt(12)), (0, 1].
  double identified_ratio = 0.25;
  /// The planner takes an identified value only where it lies more than this many of its stds from
  /// the nominal value, [0, 100]: a test against the nominal model, so that a plant whose motion
  /// is the nominal model's is planned on that model exactly, not on an estimate a rounding error
  /// away from it. 0: every identified value.
  double plan_min_deviation_std = 3.0;
  /// The finite difference of each parameter, as a fraction of its range, (0, 0.5].
  double difference = 0.01;
  /// The largest change of a parameter per window, as a fraction of its range, (0, 1].
  double max_step = 0.1;
  /// Windows between the planner model's updates (identify.plan_on_estimate), 1 .. 10000.
  int update_windows = 10;
  int threads = 1;  ///< the window's rollouts in parallel (1: on the caller's thread), 1 .. 256
  /// Plan on the estimate: every update_windows windows the planner model takes the identified
  /// parameters that plan_<parameter> selects (the others stay nominal).
  bool plan_on_estimate = true;
  bool plan_payload = true;   ///< the planner model takes the identified payload
  bool plan_kp_scale = true;  ///< ... the identified gain scale
  /// ... the identified floor friction. Off by default: the coarse planner models slip more than
  /// the plant at low friction, and the walk planning on an identified 0.3 reached its goal 3/10
  /// (on the model's 0.8: 10/10; docs/IDENTIFICATION.md).
  bool plan_floor_friction = false;
  /// ... the identified delay, which then replaces planner.compensation.actuation_delay_s (lock
  /// step). Off by default: lock-step compensation of a delay costs time (docs/ROBUSTNESS.md).
  bool plan_actuation_delay = false;
  bool payload = true;                                ///< estimate a payload on the root body
  std::vector<double> payload_range_kg = {0.0, 5.0};  ///< its prior range [kg], within 0 .. 50
  /// Where the payload sits in the root body's frame [m], each in [-0.5, 0.5]: its height always,
  /// and x, y unless payload_offset_xy estimates them (then the fit starts from them).
  std::vector<double> payload_offset = {0.0, 0.0, 0.0};
  /// Also estimate the payload's x and y in the root body's frame (with payload). Off by default:
  /// a small or centred payload leaves them unidentified, and they cost two rollouts per window.
  bool payload_offset_xy = false;
  std::vector<double> payload_offset_range_m = {-0.2, 0.2};  ///< both, [m], within -0.5 .. 0.5
  bool kp_scale = true;                             ///< estimate a scale of every actuator's gain
  std::vector<double> kp_scale_range = {0.5, 1.5};  ///< within 0.1 .. 5
  bool floor_friction = true;  ///< estimate the floor's sliding friction (as plant.perturb sets it)
  std::vector<double> floor_friction_range = {0.2, 1.5};      ///< within 0 .. 5
  bool actuation_delay = true;                                ///< estimate the actuators' delay
  std::vector<double> actuation_delay_range_s = {0.0, 0.04};  ///< [s], within 0 .. 0.2

  /// Errors in variables: when the identifier reads an estimate (the estimator in the loop, or
  /// the bridge's controller), each window's start state is uncertain too, and its errors would
  /// be fitted into the parameters (a tenth of a millimetre of root height moves the predicted
  /// contact forces more than a kilogram of payload does). These are the estimate's std of the
  /// root's height [m], its roll and pitch [rad] and its linear velocity [m/s], each in [0, 1]:
  /// the window's fit is marginalised over start-state errors of that size (0 leaves that one
  /// out). On the plant's true state they are not used.
  double estimate_height_std_m = 0.001;
  double estimate_tilt_std_rad = 0.001;
  double estimate_velocity_std_mps = 0.03;

  bool Estimates(int p) const;
  /// Whether the planner takes parameter p's identified value (plan_on_estimate and plan_<p>).
  bool Plans(int p) const;
  const std::vector<double>& Range(int p) const;
};

template <class V>
void Visit(V& v, IdentifyConfig& c) {
  v.Bool("enabled", c.enabled);
  v.Int("window_steps", c.window_steps, 1, 50);
  v.Double("velocity_noise", c.velocity_noise, 1e-9, 10.0);
  v.Double("forgetting", c.forgetting, 1e-9, 1.0);
  v.Double("prior_weight", c.prior_weight, 1e-9, 1.0);
  v.Double("identified_ratio", c.identified_ratio, 1e-9, 1.0);
  v.Double("plan_min_deviation_std", c.plan_min_deviation_std, 0.0, 100.0);
  v.Double("difference", c.difference, 1e-9, 0.5);
  v.Double("max_step", c.max_step, 1e-9, 1.0);
  v.Int("update_windows", c.update_windows, 1, 10000);
  v.Int("threads", c.threads, 1, 256);
  v.Double("estimate_height_std_m", c.estimate_height_std_m, 0.0, 1.0);
  v.Double("estimate_tilt_std_rad", c.estimate_tilt_std_rad, 0.0, 1.0);
  v.Double("estimate_velocity_std_mps", c.estimate_velocity_std_mps, 0.0, 1.0);
  v.Bool("plan_on_estimate", c.plan_on_estimate);
  v.Bool("plan_payload", c.plan_payload);
  v.Bool("plan_kp_scale", c.plan_kp_scale);
  v.Bool("plan_floor_friction", c.plan_floor_friction);
  v.Bool("plan_actuation_delay", c.plan_actuation_delay);
  v.Bool("payload", c.payload);
  v.Doubles("payload_range_kg", c.payload_range_kg, 2, 2, 0.0, 50.0);
  v.Doubles("payload_offset", c.payload_offset, 3, 3, -0.5, 0.5);
  v.Bool("payload_offset_xy", c.payload_offset_xy);
  if (c.payload_offset_xy && !c.payload)
    v.Fail("payload_offset_xy", "estimates where the payload sits, which needs payload: true");
  v.Doubles("payload_offset_range_m", c.payload_offset_range_m, 2, 2, -0.5, 0.5);
  v.Bool("kp_scale", c.kp_scale);
  v.Doubles("kp_scale_range", c.kp_scale_range, 2, 2, 0.1, 5.0);
  v.Bool("floor_friction", c.floor_friction);
  v.Doubles("floor_friction_range", c.floor_friction_range, 2, 2, 0.0, 5.0);
  v.Bool("actuation_delay", c.actuation_delay);
  v.Doubles("actuation_delay_range_s", c.actuation_delay_range_s, 2, 2, 0.0, 0.2);
  for (const auto& [name, r] :
       {std::pair<const char*, const std::vector<double>*>{"payload_range_kg", &c.payload_range_kg},
        {"kp_scale_range", &c.kp_scale_range},
        {"floor_friction_range", &c.floor_friction_range},
        {"actuation_delay_range_s", &c.actuation_delay_range_s},
        {"payload_offset_range_m", &c.payload_offset_range_m}})
    if (r->size() == 2 && (*r)[0] >= (*r)[1]) v.Fail(name, "range [low, high] needs low < high");
}

}  // namespace wbmppi
