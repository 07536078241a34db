#pragma once
/// @file
/// Predictive sampling (as in MJPC; docs/PLANNERS.md): the nominal plus N-1 noisy samples; the
/// single lowest-cost one becomes the new nominal. No averaging, no temperature.

#include "wbmppi/planner/sampling_planner.h"

namespace wbmppi {

/// One iteration: warm start, N rollouts around the nominal (sample 0 = the nominal, no noise),
/// keep the best sample's knots (ties go to the lower index, so the nominal survives a tie). If
/// every sample diverged the plan is kept. Allocation-free; independent of the thread count.
class PredictiveSampling : public SamplingPlanner {
 public:
  using SamplingPlanner::SamplingPlanner;
  const Plan& Iterate(const double* qpos, const double* qvel, double time) override;
};

}  // namespace wbmppi
