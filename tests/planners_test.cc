// The sampling planners other than MPPI (planner.algorithm), each against an oracle: the best
// constant plan on a slider, the nominal under zero noise, a shrinking but floored CEM spread, and
// annealed MPPI reducing to MPPI. Plus the properties every planner must keep: the same plan for
// any thread count and no heap allocation in an iteration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "alloc_counter.h"
#include "test_models.h"
#include "wbmppi/loop/control_step.h"
#include "wbmppi/planner/annealed_mppi.h"
#include "wbmppi/planner/cem_planner.h"
#include "wbmppi/planner/mppi_planner.h"
#include "wbmppi/planner/predictive_sampling.h"
#include "wbmppi/task/walk_task.h"

namespace wbmppi {
namespace {

using testing::AllocationCounter;
using testing::Go1Fixture;
using testing::SliderTask;

MppiConfig SliderConfig(PlannerAlgorithm a) {
  MppiConfig c;
  c.algorithm = a;
  c.samples = 16;
  c.horizon = 30;
  c.knots = 4;
  c.sigma = {0.3};
  c.lambda = 0.1;
  c.threads = 1;
  return c;
}

double BestConstantCost(const mjModel* m, double target, int steps) {
  double best = 1e300;
  for (double u = -1; u <= 1; u += 0.005)
    best = std::min(best, testing::SliderConstantCost(m, u, target, steps));
  return best;
}

// Constant plans are a subset of the cubic plans over 4 knots, so a planner that optimises at all
// should reach the best constant plan's cost (found by a grid search) from the initial hold at 0,
// from a fixed state. The margin is 0.1 %, as for MPPI (mppi_planner_test).
TEST(PlannersTest, EachPlannerReachesTheBestConstantPlanOnTheSlider) {
  ModelPtr m = testing::SliderModel();
  const double target = 0.2;
  SliderTask task(target);
  const double best_constant = BestConstantCost(m.get(), target, 30);
  for (auto a : {PlannerAlgorithm::kPredictiveSampling, PlannerAlgorithm::kCem,
                 PlannerAlgorithm::kAnnealedMppi}) {
    std::unique_ptr<Planner> p = MakePlanner(m.get(), SliderConfig(a), task);
    const double q = 0, v = 0;
    p->Iterate(&q, &v, 0.0);
    const double initial = p->nominal_cost();
    EXPECT_NEAR(initial, 30 * target * target, 1e-9);
    for (int i = 0; i < 100; ++i) p->Iterate(&q, &v, 0.0);
    p->Iterate(&q, &v, 0.0);  // its nominal is the plan the previous iterations produced
    EXPECT_LT(best_constant, 0.7 * initial);
    EXPECT_LE(p->nominal_cost(), best_constant * 1.001)
        << PlannerAlgorithmNames()[static_cast<int>(a)].first;
  }
}

TEST(PredictiveSamplingTest, ZeroNoiseReturnsTheNominal) {
  ModelPtr m = testing::SliderModel();
  SliderTask task(0.5);
  MppiConfig c = SliderConfig(PlannerAlgorithm::kPredictiveSampling);
  c.sigma = {0.0};
  PredictiveSampling p(m.get(), c, task);
  const double u = 0.37, q = 0, v = 0;
  p.ResetPlan(&u, 0.0);
  for (int i = 0; i < 3; ++i) p.Iterate(&q, &v, 0.01 * i);
  // The nominal is the warm-started plan (sample 0): kept exactly; the shift of a constant cubic
  // reproduces the constant up to rounding of the spline weights.
  for (int j = 0; j < p.plan().knots(); ++j) {
    EXPECT_EQ(p.plan().knot_values()[j], p.sample_knots(0)[j]);
    EXPECT_NEAR(p.plan().knot_values()[j], u, 1e-12);
  }
}

TEST(PredictiveSamplingTest, KeepsExactlyTheLowestCostSample) {
  ModelPtr m = testing::SliderModel();
  SliderTask task(0.5);
  PredictiveSampling p(m.get(), SliderConfig(PlannerAlgorithm::kPredictiveSampling), task);
  const double q = 0, v = 0;
  p.Iterate(&q, &v, 0.0);
  const auto& cost = p.sample_costs();
  const int best = static_cast<int>(std::min_element(cost.begin(), cost.end()) - cost.begin());
  ASSERT_GT(best, 0);  // a noisy sample beat holding 0
  for (int j = 0; j < p.plan().knots(); ++j)
    EXPECT_EQ(p.plan().knot_values()[j], p.sample_knots(best)[j]);
  EXPECT_EQ(p.best_cost(), cost[best]);
  EXPECT_EQ(p.temperature(), 0.0);
  EXPECT_FALSE(p.SetTemperature(0.5));
}

// On the slider (a convex problem near its optimum) the elites cluster, so CEM's spread shrinks
// from sigma = 0.3; with the std carried over it must shrink below half of sigma, and no knot's std
// may ever drop below the floor.
TEST(CemPlannerTest, SpreadShrinksOnAConvexProblemAndNeverDropsBelowItsFloor) {
  ModelPtr m = testing::SliderModel();
  SliderTask task(0.2);
  MppiConfig c = SliderConfig(PlannerAlgorithm::kCem);
  c.cem.iterations = 3;
  c.cem.carry_std = true;
  c.cem.min_std = 0.04;
  c.cem.elite_fraction = 0.25;
  CemPlanner p(m.get(), c, task);
  EXPECT_EQ(p.elites(), 4);
  EXPECT_EQ(p.rollouts_per_iteration(), 48);
  const double q = 0, v = 0;
  double lowest = 1e9;
  for (int i = 0; i < 30; ++i) {
    p.Iterate(&q, &v, 0.0);
    for (double s : p.knot_std()) lowest = std::min(lowest, s);
  }
  double mean = 0;
  for (double s : p.knot_std()) mean += s / p.knot_std().size();
  EXPECT_LT(mean, 0.15);
  EXPECT_GE(lowest, 0.04);
  EXPECT_NEAR(lowest, 0.04, 1e-12);  // the spread reached the floor somewhere and stopped there
}

std::vector<double> PlanAfter(const MppiConfig& c, int iterations, std::vector<double>* costs) {
  Go1Fixture f;
  WalkTask task(f.model.get(), f.task_config, c.horizon);
  std::unique_ptr<Planner> planner = MakePlanner(f.model.get(), c, task);
  planner->ResetPlan(f.model->key_ctrl, 0.0);
  for (int i = 0; i < iterations; ++i) {
    planner->Iterate(f.qpos.data(), f.qvel.data(), 0.01 * i);
    if (costs) costs->push_back(planner->nominal_cost()), costs->push_back(planner->best_cost());
  }
  const Plan& p = planner->plan();
  return std::vector<double>(p.knot_values(), p.knot_values() + p.knots() * p.nu());
}

TEST(AnnealedMppiTest, OneRefinementWithFlatAnnealingIsMppiBitForBit) {
  MppiConfig mppi;
  mppi.threads = 2;
  MppiConfig annealed = mppi;
  annealed.algorithm = PlannerAlgorithm::kAnnealedMppi;
  annealed.annealed.iterations = 1;
  annealed.annealed.iteration_rate = 0;
  annealed.annealed.horizon_rate = 0;
  std::vector<double> cm, ca;
  EXPECT_EQ(PlanAfter(mppi, 5, &cm), PlanAfter(annealed, 5, &ca));
  EXPECT_EQ(cm, ca);
  annealed.annealed.horizon_rate = 0.5;  // and the schedule does change the result
  EXPECT_NE(PlanAfter(mppi, 5, nullptr), PlanAfter(annealed, 5, nullptr));
}

TEST(AnnealedMppiTest, NoiseShrinksOverRefinementsAndGrowsAlongTheHorizon) {
  ModelPtr m = testing::SliderModel();
  SliderTask task(0.2);
  MppiConfig c = SliderConfig(PlannerAlgorithm::kAnnealedMppi);
  c.annealed.iterations = 4;
  c.annealed.iteration_rate = 1.2;
  c.annealed.horizon_rate = 0.7;
  AnnealedMppi p(m.get(), c, task);
  EXPECT_EQ(p.rollouts_per_iteration(), 64);
  EXPECT_DOUBLE_EQ(p.noise_factor(0, 3), 1.0);  // first refinement, last knot: sigma itself
  EXPECT_DOUBLE_EQ(p.noise_factor(0, 0), std::exp(-0.7));
  EXPECT_DOUBLE_EQ(p.noise_factor(3, 3), std::exp(-1.2 * 3 / 4));
  for (int r = 1; r < 4; ++r)
    for (int j = 0; j < 4; ++j) EXPECT_LT(p.noise_factor(r, j), p.noise_factor(r - 1, j));
  for (int r = 0; r < 4; ++r)
    for (int j = 1; j < 4; ++j) EXPECT_GT(p.noise_factor(r, j), p.noise_factor(r, j - 1));
}

std::vector<MppiConfig> EveryAlgorithm(int threads) {
  std::vector<MppiConfig> out;
  for (auto a : {PlannerAlgorithm::kMppi, PlannerAlgorithm::kPredictiveSampling,
                 PlannerAlgorithm::kCem, PlannerAlgorithm::kAnnealedMppi}) {
    MppiConfig c;
    c.algorithm = a;
    c.threads = threads;
    c.samples = 12;
    c.cem.iterations = 2;
    c.annealed.iterations = 2;
    out.push_back(c);
  }
  return out;
}

TEST(PlannersTest, EveryPlannerGivesTheSamePlanForOneTwoAndThreeThreads) {
  for (int k = 0; k < 4; ++k) {
    const auto one = PlanAfter(EveryAlgorithm(1)[k], 4, nullptr);
    EXPECT_EQ(one, PlanAfter(EveryAlgorithm(2)[k], 4, nullptr)) << k;
    EXPECT_EQ(one, PlanAfter(EveryAlgorithm(3)[k], 4, nullptr)) << k;
  }
}

TEST(PlannersTest, NoPlannerAllocatesInAnIteration) {
  Go1Fixture f;
  WalkTask task(f.model.get(), f.task_config, 40);
  for (const MppiConfig& c : EveryAlgorithm(2)) {
    std::unique_ptr<Planner> planner = MakePlanner(f.model.get(), c, task);
    planner->ResetPlan(f.model->key_ctrl, 0.0);
    planner->Iterate(f.qpos.data(), f.qvel.data(), 0.0);  // warm-up
    long allocations = 0;
    {
      AllocationCounter counter;
      for (int i = 1; i <= 3; ++i) planner->Iterate(f.qpos.data(), f.qvel.data(), 0.01 * i);
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0) << static_cast<int>(c.algorithm);
  }
}

TEST(PlannersTest, PlanStepWithRecordedRootPathsAllocatesNothing) {
  // The controller node's path: the planner records root paths, PlanStep copies them into a
  // PlanSample sized for them (and copies of it, as the planner thread's buffers hold).
  Go1Fixture f;
  WalkTask task(f.model.get(), f.task_config, 40);
  for (const MppiConfig& c : EveryAlgorithm(2)) {
    std::unique_ptr<Planner> planner = MakePlanner(f.model.get(), c, task);
    planner->RecordRootPaths(2);
    planner->ResetPlan(f.model->key_ctrl, 0.0);
    const PlanSample first(planner->plan(), PathValues(*planner));
    PlanSample out = first;  // a copy, as a triple buffer makes
    long allocations = 0;
    {
      AllocationCounter counter;
      for (int i = 0; i < 3; ++i)
        PlanStep(task, *planner, f.qpos.data(), f.qvel.data(), 0.01 * i, &out);
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0) << static_cast<int>(c.algorithm);
    const RootPaths r = out.paths();
    EXPECT_EQ(r.samples, c.samples);
    EXPECT_EQ(r.best, planner->root_paths().best);
    EXPECT_EQ(r.path(0)[2], f.qpos[2]);   // the start state's root height
    EXPECT_EQ(first.paths().samples, 0);  // nothing before the first iteration
  }
}

}  // namespace
}  // namespace wbmppi
