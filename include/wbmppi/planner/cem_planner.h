#pragma once
/// @file
/// The cross-entropy method over spline knots (docs/PLANNERS.md): sample around a mean with a
/// per-knot, per-actuator std; the elite samples' mean and std become the next ones, smoothed with
/// the old and floored.

#include <vector>

#include "wbmppi/planner/sampling_planner.h"

namespace wbmppi {

/// One control step: warm start the mean (the plan), restart the std at planner.sigma (or carry
/// it over, planner.cem.carry_std), then planner.cem.iterations refinements of
///   N rollouts around the mean (sample 0 = the mean) with noise std_[j, i] at knot j, actuator i;
///   elites = the E = max(1, round(elite_fraction N)) lowest-cost samples that did not diverge
///   (ties: lower index first);
///   mean <- (1 - a) elite mean + a mean, std <- max(min_std, (1 - a) elite std + a std),
///   a = smoothing; the mean is clamped to the control ranges.
/// A refinement in which every sample diverged changes nothing. Allocation-free; refinement r of
/// control step i draws its noise as iteration i * iterations + r, so results do not depend on
/// the thread count.
class CemPlanner : public SamplingPlanner {
 public:
  CemPlanner(const mjModel* model, const MppiConfig& config, Task& task);

  const Plan& Iterate(const double* qpos, const double* qvel, double time) override;
  bool ScaleNoise(double factor) override;
  int rollouts_per_iteration() const override {
    return engine_.samples() * engine_.rollouts_per_sample() * config_.cem.iterations;
  }
  double nominal_cost() const override { return nominal_cost_; }
  double best_cost() const override { return best_cost_; }

  /// The std per knot and actuator after the last iteration (K x nu, knot-major).
  const std::vector<double>& knot_std() const { return std_; }
  /// Number of elite samples per refinement.
  int elites() const { return elites_; }

 private:
  std::vector<double> std_;   // K x nu
  std::vector<double> mean_;  // K x nu scratch: elite mean
  std::vector<double> var_;   // K x nu scratch: elite variance
  std::vector<int> order_;    // N sample indices, sorted by cost
  int elites_ = 1;
  double nominal_cost_ = 0, best_cost_ = 0;
};

}  // namespace wbmppi
