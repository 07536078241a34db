// Delay compensation's prediction against the closed-form step response of the slider (a damped
// servo: x'' + 2 x' + 20 x = 20 u), through a plan that switches its target half way.
#include "wbmppi/loop/state_predictor.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_models.h"
#include "wbmppi/planner/interpolation.h"

namespace wbmppi {
namespace {

// Unit step response of x'' + 2 x' + 20 x = 20 u from rest: zeta omega = 1, omega_d = sqrt(19).
double Step(double t) {
  if (t <= 0) return 0;
  const double wd = std::sqrt(19.0);
  return 1 - std::exp(-t) * (std::cos(wd * t) + std::sin(wd * t) / wd);
}

TEST(StatePredictorTest, FollowsTheClosedFormResponseThroughAPlanSwitch) {
  ModelPtr m = testing::SliderModel();
  StatePredictor predictor(m.get(), 0.0005);
  const SplineBasis basis(Interpolation::kZero, {0.0, 0.15});
  Plan plan(basis, 1);
  plan.knot_values()[0] = 0.5;
  plan.knot_values()[1] = -0.5;
  plan.set_start_time(2.0);
  const double q = 0, v = 0;
  for (double ahead : {0.1, 0.3}) {
    predictor.Predict(&q, &v, 2.0, plan, ahead);
    // Superposition: +0.5 from 0, -1.0 from 0.15 s.
    const double expect = 0.5 * Step(ahead) - 1.0 * Step(ahead - 0.15);
    // Semi-implicit Euler with 0.5 ms steps: the error is O(h), under 1e-3 here.
    EXPECT_NEAR(predictor.qpos()[0], expect, 1e-3) << ahead;
  }
  predictor.Predict(&q, &v, 2.0, plan, 0.0);  // nothing ahead: the state itself
  EXPECT_EQ(predictor.qpos()[0], 0.0);
  EXPECT_EQ(predictor.qvel()[0], 0.0);
}

}  // namespace
}  // namespace wbmppi
