#include "wbmppi/planner/cem_planner.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace wbmppi {

CemPlanner::CemPlanner(const mjModel* model, const MppiConfig& config, Task& task)
    : SamplingPlanner(model, config, task),
      std_(static_cast<std::size_t>(engine_.knots()) * engine_.nu()),
      mean_(std_.size()),
      var_(std_.size()),
      order_(config.samples),
      elites_(std::clamp(static_cast<int>(std::lround(config.cem.elite_fraction * config.samples)),
                         1, config.samples)) {
  for (int j = 0; j < engine_.knots(); ++j)
    for (int i = 0; i < engine_.nu(); ++i)
      std_[j * engine_.nu() + i] = std::max(config_.cem.min_std, engine_.sigma()[i]);
}

bool CemPlanner::ScaleNoise(double factor) {
  if (!SamplingPlanner::ScaleNoise(factor)) return false;
  for (double& s : std_) s = std::max(config_.cem.min_std, s * factor);
  return true;
}

const Plan& CemPlanner::Iterate(const double* qpos, const double* qvel, double time) {
  const int nu = engine_.nu(), size = engine_.knots() * nu;
  const double a = config_.cem.smoothing, floor = config_.cem.min_std;
  engine_.ShiftPlan(&plan_, time);
  engine_.Begin(qpos, qvel, time, plan_);
  engine_.AttachReference(&plan_);
  if (!config_.cem.carry_std)
    for (int j = 0; j < engine_.knots(); ++j)
      for (int i = 0; i < nu; ++i) std_[j * nu + i] = std::max(floor, engine_.sigma()[i]);
  double* v = plan_.knot_values();
  for (int r = 0; r < config_.cem.iterations; ++r) {
    engine_.Rollouts(v, iteration_ * config_.cem.iterations + r, std_.data());
    const std::vector<double>& cost = engine_.sample_costs();
    const std::vector<char>& bad = engine_.sample_diverged();
    if (r == 0) nominal_cost_ = best_cost_ = cost[0];
    for (double c : cost) best_cost_ = std::min(best_cost_, c);
    std::iota(order_.begin(), order_.end(), 0);
    const int valid = static_cast<int>(std::count(bad.begin(), bad.end(), 0));
    if (valid == 0) continue;
    const int e = std::min(elites_, valid);
    std::partial_sort(order_.begin(), order_.begin() + e, order_.end(), [&](int x, int y) {
      if (bad[x] != bad[y]) return bad[y] != 0;  // diverged samples last
      return cost[x] != cost[y] ? cost[x] < cost[y] : x < y;
    });
    std::fill(mean_.begin(), mean_.end(), 0.0);
    std::fill(var_.begin(), var_.end(), 0.0);
    for (int q = 0; q < e; ++q) {
      const double* k = engine_.sample_knots(order_[q]);
      for (int i = 0; i < size; ++i) mean_[i] += k[i] / e;
    }
    for (int q = 0; q < e; ++q) {
      const double* k = engine_.sample_knots(order_[q]);
      for (int i = 0; i < size; ++i) var_[i] += (k[i] - mean_[i]) * (k[i] - mean_[i]) / e;
    }
    for (int i = 0; i < size; ++i) {
      v[i] = (1 - a) * mean_[i] + a * v[i];
      std_[i] = std::max(floor, (1 - a) * std::sqrt(var_[i]) + a * std_[i]);
    }
    engine_.ClampKnots(v);
  }
  ++iteration_;
  return plan_;
}

}  // namespace wbmppi
