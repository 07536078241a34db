#include "wbmppi/planner/mppi_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "alloc_counter.h"
#include "test_models.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/task/walk_task.h"

namespace wbmppi {
namespace {

using testing::AllocationCounter;
using testing::Go1Fixture;
using testing::SliderTask;

// ---- eq. 1 weights --------------------------------------------------------------------------

TEST(MppiWeightsTest, ExponentialMatchesHandComputedValues) {
  const double costs[3] = {1.0, 2.0, 3.0};
  double w[3];
  ASSERT_TRUE(MppiPlanner::ComputeWeights(costs, nullptr, 3, 1.0, Weighting::kExponential, w));
  const double z = 1 + std::exp(-1.0) + std::exp(-2.0);
  EXPECT_NEAR(w[0], 1 / z, 1e-15);
  EXPECT_NEAR(w[1], std::exp(-1.0) / z, 1e-15);
  EXPECT_NEAR(w[2], std::exp(-2.0) / z, 1e-15);
}

TEST(MppiWeightsTest, NormalizedDividesByTheCostRange) {
  // Range 200, lambda 0.5 -> effective temperature 100: costs 100, 200, 300 -> exp(0, -1, -2).
  const double costs[3] = {300.0, 100.0, 200.0};
  double w[3];
  ASSERT_TRUE(MppiPlanner::ComputeWeights(costs, nullptr, 3, 0.5, Weighting::kNormalized, w));
  const double z = 1 + std::exp(-1.0) + std::exp(-2.0);
  EXPECT_NEAR(w[0], std::exp(-2.0) / z, 1e-15);
  EXPECT_NEAR(w[1], 1 / z, 1e-15);
  EXPECT_NEAR(w[2], std::exp(-1.0) / z, 1e-15);
}

TEST(MppiWeightsTest, SmallLambdaSelectsTheBestSample) {
  const double costs[4] = {5.0, 4.0, 4.001, 9.0};
  double w[4];
  for (auto kind : {Weighting::kExponential, Weighting::kNormalized}) {
    ASSERT_TRUE(MppiPlanner::ComputeWeights(costs, nullptr, 4, 1e-9, kind, w));
    EXPECT_DOUBLE_EQ(w[1], 1.0);
    EXPECT_EQ(w[0] + w[2] + w[3], 0.0);
  }
}

TEST(MppiWeightsTest, EqualCostsGiveUniformWeightsAndExclusionsGetZero) {
  const double costs[3] = {2.0, 2.0, 2.0};
  const char excluded[3] = {0, 1, 0};
  double w[3];
  ASSERT_TRUE(MppiPlanner::ComputeWeights(costs, excluded, 3, 0.1, Weighting::kNormalized, w));
  EXPECT_DOUBLE_EQ(w[0], 0.5);
  EXPECT_DOUBLE_EQ(w[1], 0.0);
  EXPECT_DOUBLE_EQ(w[2], 0.5);
  const char all[3] = {1, 1, 1};
  EXPECT_FALSE(MppiPlanner::ComputeWeights(costs, all, 3, 0.1, Weighting::kNormalized, w));
}

// ---- the planner on a slider ------------------------------------------------------------------

MppiConfig SliderConfig() {
  MppiConfig c;
  c.samples = 16;
  c.horizon = 30;
  c.knots = 4;
  c.sigma = {0.3};
  c.lambda = 0.1;
  c.threads = 1;
  return c;
}

TEST(MppiPlannerTest, UpdateIsTheWeightedAverageOfSampleKnots) {  // eq. 2
  ModelPtr m = testing::SliderModel();
  SliderTask task(0.5);
  MppiPlanner planner(m.get(), SliderConfig(), task);
  const double q = 0, v = 0;
  planner.Iterate(&q, &v, 0.0);
  const auto& w = planner.sample_weights();
  for (int j = 0; j < planner.plan().knots(); ++j) {
    double expected = 0;
    for (int n = 0; n < planner.config().samples; ++n)
      expected += w[n] * planner.sample_knots(n)[j];
    expected = std::clamp(expected, -1.0, 1.0);
    EXPECT_NEAR(planner.plan().knot_values()[j], expected, 1e-12);
  }
}

TEST(MppiPlannerTest, LiveSigmaScalesTheSampleNoiseExactly) {
  // Same seed and iteration: sample knots' deviations from the nominal scale with sigma.
  ModelPtr m = testing::SliderModel();
  SliderTask task(0.5);
  MppiPlanner a(m.get(), SliderConfig(), task), b(m.get(), SliderConfig(), task);
  EXPECT_TRUE(b.ScaleNoise(2.0));
  EXPECT_TRUE(b.SetTemperature(0.25));
  EXPECT_DOUBLE_EQ(b.config().lambda, 0.25);
  EXPECT_FALSE(b.SetTemperature(-1));  // rejected: lambda must stay positive
  EXPECT_FALSE(b.ScaleNoise(0.0));
  EXPECT_DOUBLE_EQ(b.config().lambda, 0.25);
  const double q = 0, v = 0;
  a.Iterate(&q, &v, 0.0);
  b.Iterate(&q, &v, 0.0);
  for (int n = 1; n < a.config().samples; ++n) {
    const double da = a.sample_knots(n)[1] - a.sample_knots(0)[1];
    const double db = b.sample_knots(n)[1] - b.sample_knots(0)[1];
    if (std::abs(a.sample_knots(n)[1]) < 0.45) {  // not clamped at the control limits
      EXPECT_NEAR(db, 2 * da, 1e-12) << n;
    }
  }
}

TEST(MppiPlannerTest, AdoptPlanCarriesAPlanOverToOtherKnots) {
  ModelPtr m = testing::SliderModel();
  SliderTask task(0.5);
  MppiConfig c = SliderConfig();
  MppiPlanner a(m.get(), c, task);
  const double q = 0, v = 0;
  a.Iterate(&q, &v, 0.0);
  c.horizon = 2 * c.horizon;  // other knot times
  MppiPlanner b(m.get(), c, task);
  b.AdoptPlan(a.plan());
  EXPECT_EQ(b.plan().start_time(), a.plan().start_time());
  // Inside a's horizon both plans give the same controls at b's knot times.
  for (double t : b.plan().basis().times()) {
    if (t > a.plan().basis().times().back()) break;
    double ua = 0, ub = 0;
    a.plan().Evaluate(t, &ua);
    b.plan().Evaluate(t, &ub);
    EXPECT_NEAR(ua, ub, 1e-12) << t;
  }
}

TEST(MppiPlannerTest, SampleZeroIsTheNoiseFreeNominal) {
  ModelPtr m = testing::SliderModel();
  SliderTask task(0.5);
  MppiPlanner planner(m.get(), SliderConfig(), task);
  const double u0 = 0.2;
  planner.ResetPlan(&u0, 0.0);
  const double q = 0, v = 0;
  planner.Iterate(&q, &v, 0.0);
  // The warm-start shift of a constant plan is that constant up to rounding of the spline weights.
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(planner.sample_knots(0)[j], 0.2, 1e-12);
  for (int n = 1; n < planner.config().samples; ++n)
    EXPECT_GT(std::abs(planner.sample_knots(n)[0] - 0.2), 1e-9);
}

TEST(MppiPlannerTest, ReducesCostOnTheSliderBelowTheBestConstantPlan) {
  // Open-loop optimisation from a fixed state. Constant plans are a subset of cubic splines, so
  // MPPI should at least match the best of them (found by a fine grid search), and it must beat the
  // initial plan (hold at 0) by far. The target is chosen so that the best constant lies inside the
  // control range (clamping at a bound biases the MPPI mean away from it).
  ModelPtr m = testing::SliderModel();
  const double target = 0.2;
  SliderTask task(target);
  MppiConfig c = SliderConfig();
  MppiPlanner planner(m.get(), c, task);
  const double q = 0, v = 0;
  planner.Iterate(&q, &v, 0.0);
  const double initial = planner.nominal_cost();
  EXPECT_NEAR(initial, 30 * target * target, 1e-9);  // stays at 0 for all 30 steps
  for (int i = 0; i < 60; ++i) planner.Iterate(&q, &v, 0.0);
  double best_constant = 1e300, best_u = 0;
  for (double u = -1; u <= 1; u += 0.005) {
    const double cost = testing::SliderConstantCost(m.get(), u, target, c.horizon);
    if (cost < best_constant) best_constant = cost, best_u = u;
  }
  ASSERT_LT(best_u, 0.95);
  EXPECT_LT(best_constant, 0.7 * initial);
  EXPECT_LE(planner.nominal_cost(), best_constant * 1.001);
}

TEST(MppiPlannerTest, WarmStartShiftsThePlanInTime) {
  // With zero noise every sample equals the nominal, so one iteration only shifts: knot j at time
  // t + tau_j takes the old plan's value there, and past the horizon the last value is held.
  for (auto interp : {Interpolation::kLinear, Interpolation::kCubic}) {
    ModelPtr m = testing::SliderModel();
    SliderTask task(0.0);
    MppiConfig c = SliderConfig();
    c.sigma = {0.0};
    c.interpolation = interp;
    MppiPlanner planner(m.get(), c, task);
    const double u0 = -0.5;
    planner.ResetPlan(&u0, 0.0);
    const auto& tau = planner.plan().basis().times();
    auto line = [](double t) { return -0.5 + 2.0 * t; };  // within [-1, 1] over the horizon
    double* k = const_cast<double*>(planner.plan().knot_values());
    for (int j = 0; j < 4; ++j) k[j] = line(tau[j]);
    const double q = 0, v = 0;
    planner.Iterate(&q, &v, 0.01);
    EXPECT_DOUBLE_EQ(planner.plan().start_time(), 0.01);
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(planner.plan().knot_values()[j], line(tau[j] + 0.01), 1e-12);
    EXPECT_NEAR(planner.plan().knot_values()[3], line(tau[3]), 1e-12);
  }
}

TEST(MppiPlannerTest, DivergingRolloutsNeverPoisonThePlan) {
  ModelPtr m = testing::ExplodingModel();
  SliderTask task(0.0);
  MppiConfig c = SliderConfig();
  c.sigma = {0.5};
  MppiPlanner planner(m.get(), c, task);
  const double u0 = 0.0;
  planner.ResetPlan(&u0, 0.0);
  const double q = 0, v = 0;
  planner.Iterate(&q, &v, 0.0);
  int diverged = 0;
  for (int n = 0; n < c.samples; ++n) {
    diverged += planner.sample_diverged()[n];
    EXPECT_TRUE(std::isfinite(planner.sample_costs()[n]));
    if (planner.sample_diverged()[n]) {
      EXPECT_EQ(planner.sample_weights()[n], 0.0);
    }
  }
  EXPECT_GT(diverged, c.samples / 2);  // |u| > 1e-2 gives qacc > 1e10: almost every noisy sample
  EXPECT_FALSE(planner.sample_diverged()[0]);  // the nominal u = 0 stays finite
  for (int j = 0; j < 4; ++j) EXPECT_TRUE(std::isfinite(planner.plan().knot_values()[j]));
}

class NanTask : public Task {
 public:
  void BeginIteration(const mjModel*, const mjData*, double, int, double) override {}
  double StageCost(const mjModel*, const mjData*, int) const override {
    return std::numeric_limits<double>::quiet_NaN();
  }
};

TEST(MppiPlannerTest, NonFiniteCostsKeepThePreviousPlan) {
  ModelPtr m = testing::SliderModel();
  NanTask task;
  MppiPlanner planner(m.get(), SliderConfig(), task);
  const double u0 = 0.3;
  planner.ResetPlan(&u0, 0.0);
  const double q = 0, v = 0;
  planner.Iterate(&q, &v, 0.0);
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(planner.plan().knot_values()[j], 0.3, 1e-12);
}

void RecordWarning(const char*) {}

TEST(MppiPlannerTest, LeavesMujocosWarningHandlerAlone) {
  // Building planners (the viewer rebuilds them on its planner thread) must not write the
  // process-wide handler: that silenced the plant's warnings and raced with other threads.
  void (*const before)(const char*) = mju_user_warning;
  mju_user_warning = RecordWarning;
  {
    ModelPtr m = testing::SliderModel();
    SliderTask task(0.0);
    MppiPlanner planner(m.get(), SliderConfig(), task);
    const double q = 0, v = 0;
    planner.Iterate(&q, &v, 0.0);
  }
  EXPECT_EQ(mju_user_warning, &RecordWarning);
  mju_user_warning = before;
}

TEST(MppiPlannerTest, SigmaMustMatchTheActuators) {
  ModelPtr m = testing::SliderModel();
  SliderTask task(0.0);
  MppiConfig c = SliderConfig();
  c.sigma = {0.1, 0.2};
  EXPECT_THROW(MppiPlanner(m.get(), c, task), ConfigError);
}

// ---- the planner on the Go1 --------------------------------------------------------------------

std::vector<double> PlanAfter(int threads, int iterations) {
  Go1Fixture f;
  WalkTask task(f.model.get(), f.task_config, 40);
  MppiConfig c;
  c.threads = threads;
  MppiPlanner planner(f.model.get(), c, task);
  const double* home = f.model->key_ctrl;
  planner.ResetPlan(home, 0.0);
  for (int i = 0; i < iterations; ++i) planner.Iterate(f.qpos.data(), f.qvel.data(), 0.01 * i);
  const Plan& p = planner.plan();
  return std::vector<double>(p.knot_values(), p.knot_values() + p.knots() * p.nu());
}

TEST(MppiPlannerTest, IdenticalPlansForOneAndTwoThreads) {
  const auto one = PlanAfter(1, 5);
  const auto two = PlanAfter(2, 5);
  const auto three = PlanAfter(3, 5);
  ASSERT_EQ(one.size(), 48u);
  EXPECT_EQ(one, two);  // bitwise
  EXPECT_EQ(one, three);
}

TEST(MppiPlannerTest, NoHeapAllocationInAPlanningIteration) {
  Go1Fixture f;
  WalkTask task(f.model.get(), f.task_config, 40);
  for (auto interp : {Interpolation::kCubic, Interpolation::kDirect}) {
    MppiConfig c;
    c.threads = 2;
    c.interpolation = interp;
    MppiPlanner planner(f.model.get(), c, task);
    planner.ResetPlan(f.model->key_ctrl, 0.0);
    planner.Iterate(f.qpos.data(), f.qvel.data(), 0.0);  // warm-up
    long allocations = 0;
    {
      AllocationCounter counter;
      for (int i = 1; i <= 5; ++i) planner.Iterate(f.qpos.data(), f.qvel.data(), 0.01 * i);
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0);
  }
}

TEST(MppiPlannerTest, PiecewiseConstantWarmStartShiftsByWholeKnotsAtAccumulatedPlantTimes) {
  // Direct and zero-order-hold plans re-planned every 0.01 s at plant times summed from 0.002 s
  // steps (as the runners do): each iteration must move every knot value one knot period earlier.
  // Before the knot-time tolerance about three knots in four kept their old value.
  for (auto interp : {Interpolation::kDirect, Interpolation::kZero}) {
    ModelPtr m = testing::SliderModel();
    SliderTask task(0.0);
    MppiConfig c = SliderConfig();
    c.sigma = {0.0};
    c.interpolation = interp;
    c.dt = 0.01;
    c.horizon = 40;
    c.knots = 40;   // zero order hold with one knot per step: the same layout as direct
    c.samples = 1;  // the update is then the nominal itself, exactly (weight 1)
    MppiPlanner planner(m.get(), c, task);
    const int k = planner.plan().knots();
    ASSERT_EQ(k, 40);
    double* v = const_cast<double*>(planner.plan().knot_values());
    for (int j = 0; j < k; ++j) v[j] = -0.9 + 0.04 * j;  // distinct values, within [-1, 1]
    double t = 0;
    std::vector<double> before(v, v + k);
    int unshifted = 0;
    for (int it = 1; it <= 50; ++it) {
      for (int s = 0; s < 5; ++s) t += 0.002;
      const double q = 0, vel = 0;
      planner.Iterate(&q, &vel, t);
      const double* now = planner.plan().knot_values();
      for (int j = 0; j + 1 < k; ++j) unshifted += now[j] != before[j + 1];
      EXPECT_EQ(now[k - 1], before[k - 1]);  // past the horizon the last value is held
      before.assign(now, now + k);
    }
    EXPECT_EQ(unshifted, 0) << (interp == Interpolation::kDirect ? "direct" : "zero");
  }
}

TEST(MppiPlannerTest, ZeroOrderHoldGivesEveryKnotAnEqualShareOfTheHorizon) {
  // K knots over T steps: every knot drives floor(T/K) or ceil(T/K) rollout steps. Before, with
  // knots spread over 0 .. (T-1) dt, the last of 4 knots drove 1 of 40 steps (and none for T = 10,
  // 20 or 100, its time rounding above the last step's).
  for (int horizon : {10, 20, 37, 40, 100}) {
    for (int knots : {1, 2, 3, 4, 7}) {
      MppiConfig c = SliderConfig();
      c.interpolation = Interpolation::kZero;
      c.horizon = horizon;
      c.knots = knots;
      const SplineBasis basis(Interpolation::kZero, KnotTimes(c));
      std::vector<int> steps(knots, 0);
      std::vector<double> w(knots);
      for (int s = 0; s < horizon; ++s) {
        basis.Weights(s * c.dt, w.data());
        for (int j = 0; j < knots; ++j) steps[j] += w[j] == 1.0;
      }
      for (int j = 0; j < knots; ++j) {
        EXPECT_GE(steps[j], horizon / knots) << "T " << horizon << " K " << knots << " knot " << j;
        EXPECT_LE(steps[j], (horizon + knots - 1) / knots) << "T " << horizon << " K " << knots;
      }
    }
  }
}

TEST(MppiPlannerTest, DirectInterpolationHasOneKnotPerStep) {
  Go1Fixture f;
  WalkTask task(f.model.get(), f.task_config, 40);
  MppiConfig c;
  c.interpolation = Interpolation::kDirect;
  c.threads = 1;
  MppiPlanner planner(f.model.get(), c, task);
  EXPECT_EQ(planner.plan().knots(), 40);
}

}  // namespace
}  // namespace wbmppi
