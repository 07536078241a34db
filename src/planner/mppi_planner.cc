#include "wbmppi/planner/mppi_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wbmppi {

MppiPlanner::MppiPlanner(const mjModel* model, const MppiConfig& config, Task& task)
    : config_(config),
      engine_(model, config, task),
      plan_(engine_.basis(), engine_.nu()),
      weights_(config.samples, 0.0) {
  const mjModel* m = engine_.model();
  std::vector<double> mid(m->nu);
  for (int i = 0; i < m->nu; ++i)
    mid[i] = 0.5 * (m->actuator_ctrlrange[2 * i] + m->actuator_ctrlrange[2 * i + 1]);
  ResetPlan(mid.data(), 0.0);
}

void MppiPlanner::ResetPlan(const double* u, double t) {
  const int nu = engine_.nu();
  double* v = plan_.knot_values();
  for (int j = 0; j < engine_.knots(); ++j) std::copy(u, u + nu, v + j * nu);
  engine_.ClampKnots(v);
  plan_.set_start_time(t);
}

bool MppiPlanner::SetTemperature(double lambda) {
  if (!(lambda > 0) || !std::isfinite(lambda)) return false;
  config_.lambda = lambda;
  return true;
}

bool MppiPlanner::ScaleNoise(double factor) {
  if (!(factor > 0) || !std::isfinite(factor)) return false;
  engine_.scale_sigma(factor);
  return true;
}

void MppiPlanner::AdoptPlan(const Plan& other) { engine_.Resample(other, &plan_); }

double MppiPlanner::best_cost() const {
  const std::vector<double>& c = engine_.sample_costs();
  return *std::min_element(c.begin(), c.end());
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

const Plan& MppiPlanner::Iterate(const double* qpos, const double* qvel, double time) {
  engine_.ShiftPlan(&plan_, time);
  engine_.Begin(qpos, qvel, time, plan_);
  engine_.Rollouts(plan_.knot_values(), iteration_);

  const int samples = engine_.samples();
  const bool any = ComputeWeights(engine_.sample_costs().data(), engine_.sample_diverged().data(),
                                  samples, config_.lambda, config_.weighting, weights_.data());
  if (any) {
    const int size = engine_.knots() * engine_.nu();
    double* v = plan_.knot_values();
    std::fill(v, v + size, 0.0);
    for (int n = 0; n < samples; ++n) {
      if (weights_[n] == 0) continue;
      const double* k = engine_.sample_knots(n);
      for (int i = 0; i < size; ++i) v[i] += weights_[n] * k[i];
    }
    engine_.ClampKnots(v);
  }
  ++iteration_;
  return plan_;
}

std::unique_ptr<Planner> MakePlanner(const mjModel* model, const MppiConfig& config, Task& task) {
  return std::make_unique<MppiPlanner>(model, config, task);
}

}  // namespace wbmppi
