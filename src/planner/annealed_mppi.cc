#include "wbmppi/planner/annealed_mppi.h"

#include <algorithm>
#include <cmath>

#include "wbmppi/planner/mppi_planner.h"

namespace wbmppi {

AnnealedMppi::AnnealedMppi(const mjModel* model, const MppiConfig& config, Task& task)
    : SamplingPlanner(model, config, task),
      factor_(static_cast<std::size_t>(config.annealed.iterations) * engine_.knots()),
      std_(static_cast<std::size_t>(engine_.knots()) * engine_.nu()),
      weights_(config.samples, 0.0) {
  const AnnealedConfig& c = config_.annealed;
  const std::vector<double>& tau = engine_.basis().times();
  const double last = tau.back();
  for (int r = 0; r < c.iterations; ++r)
    for (int j = 0; j < engine_.knots(); ++j) {
      const double along = last > 0 ? tau[j] / last : 1.0;  // 0 at the start, 1 at the end
      factor_[r * engine_.knots() + j] =
          std::exp(-c.iteration_rate * r / c.iterations - c.horizon_rate * (1.0 - along));
    }
}

bool AnnealedMppi::SetTemperature(double lambda) {
  if (!(lambda > 0) || !std::isfinite(lambda)) return false;
  config_.lambda = lambda;
  return true;
}

const Plan& AnnealedMppi::Iterate(const double* qpos, const double* qvel, double time) {
  const int nu = engine_.nu(), knots = engine_.knots();
  const int samples = engine_.samples(), n = config_.annealed.iterations;
  engine_.ShiftPlan(&plan_, time);
  engine_.Begin(qpos, qvel, time, plan_);
  engine_.AttachReference(&plan_);
  double* v = plan_.knot_values();
  for (int r = 0; r < n; ++r) {
    for (int j = 0; j < knots; ++j)
      for (int i = 0; i < nu; ++i) std_[j * nu + i] = engine_.sigma()[i] * factor_[r * knots + j];
    engine_.Rollouts(v, iteration_ * n + r, std_.data());
    const std::vector<double>& cost = engine_.sample_costs();
    if (r == 0) nominal_cost_ = best_cost_ = cost[0];
    for (double c : cost) best_cost_ = std::min(best_cost_, c);
    const bool any =
        MppiPlanner::ComputeWeights(cost.data(), engine_.sample_diverged().data(), samples,
                                    config_.lambda, config_.weighting, weights_.data());
    if (any) MppiPlanner::WeightedAverage(engine_, weights_.data(), v);
  }
  ++iteration_;
  return plan_;
}

}  // namespace wbmppi
