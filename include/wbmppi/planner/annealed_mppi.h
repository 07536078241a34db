#pragma once
/// @file
/// Annealed MPPI (DIAL-MPC style; docs/PLANNERS.md): several MPPI refinements per control step, the
/// noise shrinking with the refinement and growing along the horizon.

#include <vector>

#include "wbmppi/planner/sampling_planner.h"

namespace wbmppi {

/// One control step: warm start, then planner.annealed.iterations = n refinements r = 0..n-1 of
///   N rollouts around the plan with knot j's std sigma_i * f(r, j),
///   f(r, j) = exp(-iteration_rate * r / n - horizon_rate * (1 - tau_j / tau_last)),
///   MPPI weights (planner.lambda, planner.weighting) and the weighted average of the knots.
/// With n = 1 and both rates 0 this is MppiPlanner, bit for bit. Refinement r of control step i
/// draws its noise as iteration i * n + r. Allocation-free; independent of the thread count.
class AnnealedMppi : public SamplingPlanner {
 public:
  AnnealedMppi(const mjModel* model, const MppiConfig& config, Task& task);

  const Plan& Iterate(const double* qpos, const double* qvel, double time) override;
  bool SetTemperature(double lambda) override;
  double temperature() const override { return config_.lambda; }
  int rollouts_per_iteration() const override {
    return engine_.samples() * engine_.rollouts_per_sample() * config_.annealed.iterations;
  }
  /// The nominal's cost in the first refinement (the warm-started plan), and the lowest cost of
  /// any sample of the step.
  double nominal_cost() const override { return nominal_cost_; }
  double best_cost() const override { return best_cost_; }

  /// The noise factor f(r, j) of refinement r at knot j.
  double noise_factor(int r, int j) const { return factor_[r * engine_.knots() + j]; }

 private:
  std::vector<double> factor_;   // n x K
  std::vector<double> std_;      // K x nu
  std::vector<double> weights_;  // N
  double nominal_cost_ = 0, best_cost_ = 0;
};

}  // namespace wbmppi
