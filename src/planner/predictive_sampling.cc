#include "wbmppi/planner/predictive_sampling.h"

#include <algorithm>

namespace wbmppi {

const Plan& PredictiveSampling::Iterate(const double* qpos, const double* qvel, double time) {
  engine_.ShiftPlan(&plan_, time);
  engine_.Begin(qpos, qvel, time, plan_);
  engine_.AttachReference(&plan_);
  engine_.Rollouts(plan_.knot_values(), iteration_);
  const int best = BestSample();
  if (best >= 0) {
    const double* k = engine_.sample_knots(best);
    std::copy(k, k + engine_.knots() * engine_.nu(), plan_.knot_values());
  }
  ++iteration_;
  return plan_;
}

}  // namespace wbmppi
