#include "wbmppi/planner/mppi_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wbmppi {

MppiPlanner::MppiPlanner(const mjModel* model, const MppiConfig& config, Task& task)
    : SamplingPlanner(model, config, task), weights_(config.samples, 0.0) {}

bool MppiPlanner::SetTemperature(double lambda) {
  if (!(lambda > 0) || !std::isfinite(lambda)) return false;
  config_.lambda = lambda;
  return true;
}

bool MppiPlanner::ComputeWeights(const double* costs, const char* excluded, int n, double lambda,
                                 Weighting weighting, double* weights) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (int i = 0; i < n; ++i) {
    weights[i] = 0;
    if (excluded && excluded[i]) continue;
    lo = std::min(lo, costs[i]);
    hi = std::max(hi, costs[i]);
  }
  if (!(lo <= hi)) return false;
  double scale = lambda;
  if (weighting == Weighting::kNormalized) scale = lambda * (hi > lo ? hi - lo : 1.0);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    if (excluded && excluded[i]) continue;
    weights[i] = std::exp(-(costs[i] - lo) / scale);
    sum += weights[i];
  }
  for (int i = 0; i < n; ++i) weights[i] /= sum;  // sum >= 1: the best sample has weight exp(0)
  return true;
}

void MppiPlanner::WeightedAverage(const RolloutEngine& engine, const double* weights, double* v) {
  const int size = engine.knots() * engine.nu();
  std::fill(v, v + size, 0.0);
  for (int n = 0; n < engine.samples(); ++n) {
    if (weights[n] == 0) continue;
    const double* k = engine.sample_knots(n);
    for (int i = 0; i < size; ++i) v[i] += weights[n] * k[i];
  }
  engine.ClampKnots(v);
}

const Plan& MppiPlanner::Iterate(const double* qpos, const double* qvel, double time) {
  engine_.ShiftPlan(&plan_, time);
  engine_.Begin(qpos, qvel, time, plan_);
  engine_.AttachReference(&plan_);
  engine_.Rollouts(plan_.knot_values(), iteration_);

  const int samples = engine_.samples();
  const bool any = ComputeWeights(engine_.sample_costs().data(), engine_.sample_diverged().data(),
                                  samples, config_.lambda, config_.weighting, weights_.data());
  if (any) WeightedAverage(engine_, weights_.data(), plan_.knot_values());
  ++iteration_;
  return plan_;
}

}  // namespace wbmppi
