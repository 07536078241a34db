#include "wbmppi/planner/sampling_planner.h"

#include <algorithm>
#include <cmath>

namespace wbmppi {

SamplingPlanner::SamplingPlanner(const mjModel* model, const MppiConfig& config, Task& task)
    : config_(config), engine_(model, config, task), plan_(engine_.basis(), engine_.nu()) {
  const mjModel* m = engine_.model();
  std::vector<double> mid(m->nu);
  for (int i = 0; i < m->nu; ++i)
    mid[i] = 0.5 * (m->actuator_ctrlrange[2 * i] + m->actuator_ctrlrange[2 * i + 1]);
  ResetPlan(mid.data(), 0.0);
}

void SamplingPlanner::ResetPlan(const double* u, double t) { engine_.ResetKnots(u, t, &plan_); }

bool SamplingPlanner::ScaleNoise(double factor) {
  if (!(factor > 0) || !std::isfinite(factor)) return false;
  engine_.scale_sigma(factor);
  return true;
}

void SamplingPlanner::AdoptPlan(const Plan& other) { engine_.Resample(other, &plan_); }

double SamplingPlanner::best_cost() const {
  const std::vector<double>& c = engine_.sample_costs();
  return *std::min_element(c.begin(), c.end());
}

RootPaths SamplingPlanner::root_paths() const {
  RootPaths r = engine_.root_paths();
  if (r.samples > 0) r.best = BestSample();
  return r;
}

int SamplingPlanner::BestSample() const {
  const std::vector<double>& c = engine_.sample_costs();
  const std::vector<char>& bad = engine_.sample_diverged();
  int best = -1;
  for (int n = 0; n < engine_.samples(); ++n)
    if (!bad[n] && (best < 0 || c[n] < c[best])) best = n;
  return best;
}

}  // namespace wbmppi
