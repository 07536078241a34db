#pragma once
/// @file
/// MPPI planner parameters (SPEC S4). Defaults are the paper's hardware values.

#include <cstdint>
#include <vector>

#include "wbmppi/config/fields.h"
#include "wbmppi/planner/interpolation.h"

namespace wbmppi {

/// How sample costs L_n become weights w_n.
enum class Weighting {
  kExponential,  ///< paper eq. 1: w_n ∝ exp(-(L_n - L_min) / lambda)
  kNormalized,   ///< the paper's code: w_n ∝ exp(-(L_n - L_min) / (lambda (L_max - L_min)))
};

struct MppiConfig {
  int samples = 30;  ///< N, rollouts per iteration (sample 0 is the noise-free nominal)
  int horizon = 40;  ///< T, steps per rollout
  double dt = 0.01;  ///< planning model timestep [s]; overrides the model's own
  int knots = 4;     ///< K, spline knots (ignored for direct; see KnotTimes for their placement)
  Interpolation interpolation = Interpolation::kCubic;
  /// Noise std per actuator [rad]: either 3 values (hip, thigh, calf; repeated per leg), or one per
  /// actuator.
  std::vector<double> sigma = {0.06, 0.2, 0.2};
  double lambda = 0.1;  ///< temperature (unit of cost for kExponential; a fraction of the range for
                        ///< kNormalized)
  Weighting weighting = Weighting::kNormalized;
  double rate_hz = 100;     ///< planning / control update rate [Hz]
  int threads = 0;          ///< rollout workers including the caller; 0 = all cores
  std::uint64_t seed = 42;  ///< noise seed
  double divergence_cost =
      1e12;  ///< cost given to a rollout that diverges (finite, never weighted)
};

inline const EnumNames<Interpolation>& InterpolationNames() {
  static const EnumNames<Interpolation> names = {{"direct", Interpolation::kDirect},
                                                 {"zero", Interpolation::kZero},
                                                 {"linear", Interpolation::kLinear},
                                                 {"cubic", Interpolation::kCubic}};
  return names;
}

inline const EnumNames<Weighting>& WeightingNames() {
  static const EnumNames<Weighting> names = {{"exponential", Weighting::kExponential},
                                             {"normalized", Weighting::kNormalized}};
  return names;
}

template <class V>
void Visit(V& v, MppiConfig& c) {
  v.Int("samples", c.samples, 1, 100000);
  v.Int("horizon", c.horizon, 2, 10000);
  v.Double("dt", c.dt, 1e-4, 0.1);
  v.Int("knots", c.knots, 1, 10000);
  v.Enum("interpolation", c.interpolation, InterpolationNames());
  v.Doubles("sigma", c.sigma, 1, 1000, 0.0, 10.0);
  v.Double("lambda", c.lambda, 1e-9, 1e9);
  v.Enum("weighting", c.weighting, WeightingNames());
  v.Double("rate_hz", c.rate_hz, 0.1, 10000);
  v.Int("threads", c.threads, 0, 1024);
  v.UInt64("seed", c.seed);
  v.Double("divergence_cost", c.divergence_cost, 1.0, 1e300);
  // Cross-field rules.
  if ((c.interpolation == Interpolation::kCubic || c.interpolation == Interpolation::kLinear) &&
      c.knots < 2)
    v.Fail("knots",
           "= " + std::to_string(c.knots) + " is outside the allowed range [2, horizon] for " +
               (c.interpolation == Interpolation::kCubic ? "cubic" : "linear") + " interpolation");
  if (c.interpolation != Interpolation::kDirect && c.knots > c.horizon)
    v.Fail("knots", "= " + std::to_string(c.knots) +
                        " is outside the allowed range [1, horizon = " + std::to_string(c.horizon) +
                        "]");
}

}  // namespace wbmppi
