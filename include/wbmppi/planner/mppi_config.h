#pragma once
/// @file
/// Sampling planner parameters (docs/PLANNERS.md): the shared ones (samples, horizon, knots, noise,
/// rate, seed) and each algorithm's own. Defaults are the paper's MPPI hardware values, apart from
/// the noise, which depends on the robot (each robot's config gives its own). The loops' delay
/// compensation, in the same `planner` section of a config, is compensation_config.h's.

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

/// Which update rule turns the rollouts into the next plan (planner/planner.h: MakePlanner).
enum class PlannerAlgorithm {
  kMppi,                ///< the paper's: cost-weighted average of the samples (eq. 1-2)
  kPredictiveSampling,  ///< MJPC's: the single lowest-cost sample (the nominal included)
  kCem,                 ///< cross-entropy: mean and per-knot std of the elite samples
  kAnnealedMppi,        ///< DIAL-MPC-style: several MPPI refinements per step, annealed noise
};

inline const EnumNames<PlannerAlgorithm>& PlannerAlgorithmNames() {
  static const EnumNames<PlannerAlgorithm> names = {
      {"mppi", PlannerAlgorithm::kMppi},
      {"predictive_sampling", PlannerAlgorithm::kPredictiveSampling},
      {"cem", PlannerAlgorithm::kCem},
      {"annealed_mppi", PlannerAlgorithm::kAnnealedMppi}};
  return names;
}

/// Cross-entropy method (planner.cem).
struct CemConfig {
  double elite_fraction = 0.2;  ///< share of the N samples that are elites (at least one)
  /// new = (1 - smoothing) * elite statistic + smoothing * old, for the mean and the std
  double smoothing = 0.0;
  double min_std = 0.01;  ///< floor on every knot's std [control units, rad for servos]
  int iterations = 1;     ///< refinements per control step (each N rollouts)
  /// Keep each knot's std from one control step to the next (else restart it at planner.sigma).
  bool carry_std = false;
};

template <class V>
void Visit(V& v, CemConfig& c) {
  v.Double("elite_fraction", c.elite_fraction, 1e-6, 1.0);
  v.Double("smoothing", c.smoothing, 0.0, 0.999);
  v.Double("min_std", c.min_std, 0.0, 10.0);
  v.Int("iterations", c.iterations, 1, 100);
  v.Bool("carry_std", c.carry_std);
}

/// Annealed MPPI (planner.annealed): refinement r = 0..n-1 of a control step samples knot j with
/// std sigma * exp(-iteration_rate * r / n - horizon_rate * (1 - tau_j / tau_last)), the
/// DIAL-MPC schedule (docs/PLANNERS.md) with iteration_rate = 1 / beta1 and horizon_rate = 1 /
/// beta2: the noise shrinks over the refinements and grows along the horizon. Both rates 0: flat.
struct AnnealedConfig {
  int iterations = 3;           ///< n, MPPI refinements per control step (each N rollouts)
  double iteration_rate = 1.0;  ///< 1 / beta1
  double horizon_rate = 0.5;    ///< 1 / beta2
};

template <class V>
void Visit(V& v, AnnealedConfig& c) {
  v.Int("iterations", c.iterations, 1, 100);
  v.Double("iteration_rate", c.iteration_rate, 0.0, 100.0);
  v.Double("horizon_rate", c.horizon_rate, 0.0, 100.0);
}

enum class RobustMode {
  kEach,    ///< every sample rolled out in every model, its costs aggregated (N x M rollouts)
  kSpread,  ///< sample n rolled out in model n mod M only (N rollouts)
};
enum class RobustAggregate { kMean, kWorst, kCvar };

inline const EnumNames<RobustMode>& RobustModeNames() {
  static const EnumNames<RobustMode> names = {{"each", RobustMode::kEach},
                                              {"spread", RobustMode::kSpread}};
  return names;
}

inline const EnumNames<RobustAggregate>& RobustAggregateNames() {
  static const EnumNames<RobustAggregate> names = {{"mean", RobustAggregate::kMean},
                                                   {"worst", RobustAggregate::kWorst},
                                                   {"cvar", RobustAggregate::kCvar}};
  return names;
}

/// Domain-randomised rollouts (planner.robust): M planner models drawn once, seeded, from the
/// ranges below (each [low, high], drawn uniformly; the plant.perturb quantity of the same name),
/// model 0 the nominal one when include_nominal. models 1 is off (the nominal model alone).
struct RobustConfig {
  int models = 1;  ///< M
  RobustMode mode = RobustMode::kEach;
  RobustAggregate aggregate = RobustAggregate::kMean;
  double cvar_alpha = 0.5;  ///< cvar: the mean of the worst ceil(alpha M) costs, (0, 1]
  bool include_nominal = true;
  std::uint64_t seed = 7;                       ///< model draw seed
  std::vector<double> payload_kg = {0.0, 0.0};  ///< on the root body's centre of mass [kg]
  std::vector<double> mass_scale = {1.0, 1.0};  ///< every body
  std::vector<double> kp_scale = {1.0, 1.0};    ///< every actuator's gain
  std::vector<double> damping_scale = {1.0, 1.0};
  std::vector<double> floor_friction = {-1.0, -1.0};  ///< negative: unchanged
};

template <class V>
void Visit(V& v, RobustConfig& c) {
  v.Int("models", c.models, 1, 64);
  v.Enum("mode", c.mode, RobustModeNames());
  v.Enum("aggregate", c.aggregate, RobustAggregateNames());
  v.Double("cvar_alpha", c.cvar_alpha, 1e-9, 1.0);
  v.Bool("include_nominal", c.include_nominal);
  v.UInt64("seed", c.seed);
  v.Doubles("payload_kg", c.payload_kg, 2, 2, 0.0, 50.0);
  v.Doubles("mass_scale", c.mass_scale, 2, 2, 0.2, 5.0);
  v.Doubles("kp_scale", c.kp_scale, 2, 2, 0.1, 5.0);
  v.Doubles("damping_scale", c.damping_scale, 2, 2, 0.0, 10.0);
  v.Doubles("floor_friction", c.floor_friction, 2, 2, -1.0, 5.0);
  for (const auto& [name, r] :
       {std::pair<const char*, const std::vector<double>*>{"payload_kg", &c.payload_kg},
        {"mass_scale", &c.mass_scale},
        {"kp_scale", &c.kp_scale},
        {"damping_scale", &c.damping_scale},
        {"floor_friction", &c.floor_friction}})
    if (r->size() == 2 && (*r)[0] > (*r)[1]) v.Fail(name, "range [low, high] needs low <= high");
  if (c.floor_friction.size() == 2 && (c.floor_friction[0] < 0) != (c.floor_friction[1] < 0))
    v.Fail("floor_friction", "both ends negative (unchanged) or both in [0, 5]");
}

struct MppiConfig {
  PlannerAlgorithm algorithm = PlannerAlgorithm::kMppi;
  RobustConfig robust;
  CemConfig cem;
  AnnealedConfig annealed;
  int samples = 30;  ///< N, rollouts per iteration (sample 0 is the noise-free nominal)
  int horizon = 40;  ///< T, steps per rollout
  double dt = 0.01;  ///< planning model timestep [s]; overrides the model's own
  int knots = 4;     ///< K, spline knots (ignored for direct; see KnotTimes for their placement)
  Interpolation interpolation = Interpolation::kCubic;
  /// Noise std per actuator [control units: rad for position servos, N m for motors]: one per
  /// actuator, or a pattern that repeats in actuator order (the Go1's configs: hip, thigh, calf
  /// 0.06, 0.2, 0.2 repeated per leg). The default, one value for every actuator, is no robot's.
  std::vector<double> sigma = {0.1};
  double lambda = 0.1;  ///< temperature of mppi and annealed_mppi (unit of cost for kExponential;
                        ///< a fraction of the range for kNormalized)
  Weighting weighting = Weighting::kNormalized;
  double rate_hz = 100;     ///< planning / control update rate [Hz]
  int threads = 0;          ///< rollout workers including the caller; 0 = all cores
  std::uint64_t seed = 42;  ///< noise seed
  double divergence_cost =
      1e12;  ///< cost given to a rollout that diverges (finite, never weighted)
  /// Every rollout's first step starts from the same state, so its position and velocity stages
  /// (kinematics, collision, inertia, constraint set-up) are computed once per worker and rollout
  /// model and reused: bit-identical results, about 1 % fewer instructions at T 40. false: every
  /// rollout steps from scratch (for checking).
  bool share_first_step = true;
  /// Real time only: the fraction of the period (1 / rate_hz) an iteration's rollouts may take on
  /// the wall clock. A rollout that would end later is not started; the iteration plans on the
  /// samples that ran (the nominal always runs) and the summary reports how many did not. So an
  /// iteration that cannot fit the period degrades to fewer samples instead of arriving late.
  /// 0: no limit. Lock step ignores it (its results never depend on the machine's speed).
  double time_budget = 0;
  /// The plan's knots are offsets from the task's reference controls (Task::ReferenceControl: for
  /// the walk family the gait's joint targets, step by step over the horizon) instead of the
  /// controls themselves: a rollout's control at step k is the reference at step k plus the spline
  /// of the sample's offsets, clamped to the control range, and the plan carries the reference it
  /// was planned on (Plan::feedforward). A gait's swing, faster than the knots can follow, then
  /// comes from the reference; the samples explore corrections to it. Needs a task with reference
  /// controls (servo targets) and is checked at setup.
  bool feedforward = false;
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
  v.Enum("algorithm", c.algorithm, PlannerAlgorithmNames());
  v.Struct("cem", c.cem);
  v.Struct("annealed", c.annealed);
  v.Struct("robust", c.robust);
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
  v.Bool("share_first_step", c.share_first_step);
  v.Double("time_budget", c.time_budget, 0.0, 1.0);
  v.Bool("feedforward", c.feedforward);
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
