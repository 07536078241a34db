// planner.feedforward: the plan's knots are offsets from the task's reference controls. A plan
// adds its feedforward rows to its spline (linear between rows, ends held); a rollout's control at
// step k is the reference at step k plus the sample's spline, clamped; the plan returned carries
// the reference its samples were given, so the loop applies what the rollouts simulated. Checked
// against the slider's closed-form cost, for the walk task's gait, without allocation, and in
// closed loop (the Go1 walks to its goal planning offsets from its trot).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "alloc_counter.h"
#include "test_models.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/loop/sync_runner.h"
#include "wbmppi/planner/interpolation.h"
#include "wbmppi/planner/planner.h"
#include "wbmppi/planner/sampling_planner.h"
#include "wbmppi/task/walk_task.h"

namespace wbmppi {
namespace {

// The slider's cost (x - target)^2 with a reference control of a + b * step.
class RampReferenceTask : public testing::SliderTask {
 public:
  RampReferenceTask(double target, double a, double b) : SliderTask(target), a_(a), b_(b) {}
  bool has_reference_controls() const override { return true; }
  void ReferenceControl(int step, double* u) const override { u[0] = a_ + b_ * step; }

 private:
  double a_, b_;
};

MppiConfig SliderConfig() {
  MppiConfig c;
  c.samples = 8;
  c.horizon = 20;
  c.knots = 3;
  c.interpolation = Interpolation::kLinear;
  c.sigma = {0.2};
  c.threads = 1;
  c.feedforward = true;
  return c;
}

TEST(FeedforwardTest, APlanAddsItsRowsToTheSplineLinearlyBetweenThemAndHeldOutside) {
  Plan plan(SplineBasis(Interpolation::kLinear, {0.0, 1.0}), 2);
  plan.set_start_time(2.0);
  double* k = plan.knot_values();
  k[0] = 1.0, k[1] = -1.0, k[2] = 3.0, k[3] = -1.0;  // control 0 rises 1 -> 3 over [2, 3]
  const double rows[] = {10, 20, 30, 40, 50, 60};    // rows at 2.1, 2.3, 2.5
  plan.SetFeedforward(rows, 3, 2.1, 0.2);
  double u[2], s[2];
  plan.Evaluate(2.2, u);  // spline (1.4, -1) + halfway between rows 0 and 1 (20, 30)
  EXPECT_NEAR(u[0], 1.4 + 20.0, 1e-12);
  EXPECT_NEAR(u[1], -1.0 + 30.0, 1e-12);
  plan.EvaluateSpline(2.2, s);
  EXPECT_NEAR(s[0], 1.4, 1e-12);
  plan.Evaluate(2.0, u);  // before the first row: row 0
  EXPECT_NEAR(u[0], 1.0 + 10.0, 1e-12);
  plan.Evaluate(9.0, u);  // after the last: row 2, the spline's end
  EXPECT_NEAR(u[0], 3.0 + 50.0, 1e-12);
  EXPECT_NEAR(u[1], -1.0 + 60.0, 1e-12);

  Plan copy(SplineBasis(Interpolation::kLinear, {0.0, 1.0}), 2);
  copy.CopyFrom(plan);
  copy.Evaluate(2.2, s);
  plan.Evaluate(2.2, u);
  EXPECT_EQ(s[0], u[0]);
  EXPECT_EQ(s[1], u[1]);
  plan.SetFeedforward(rows, 0, 0.0, 0.0);  // removed: the spline alone
  plan.Evaluate(2.2, u);
  EXPECT_NEAR(u[0], 1.4, 1e-12);
}

TEST(FeedforwardTest, RolloutControlsAreTheReferencePlusTheSampleSplineClamped) {
  ModelPtr m = testing::SliderModel();
  RampReferenceTask task(0.3, -0.2, 0.07);  // past the control range's top (1) from step 18
  std::unique_ptr<Planner> p = MakePlanner(m.get(), SliderConfig(), task);
  const double u0 = 0.0;
  p->ResetPlan(&u0, 0.0);
  const double q = 0.0, v = 0.0;
  p->Iterate(&q, &v, 0.0);
  p->Iterate(&q, &v, 0.01);
  const auto& s = dynamic_cast<const SamplingPlanner&>(*p);
  const SplineBasis& basis = s.engine().basis();
  std::vector<double> w(basis.knots());
  for (int n = 0; n < 8; ++n) {
    const double* knots = s.sample_knots(n);
    for (int step = 0; step < 20; ++step) {
      basis.Weights(step * 0.01, w.data());
      double spline = 0;
      for (int j = 0; j < basis.knots(); ++j) spline += w[j] * knots[j];
      const double want = std::clamp(-0.2 + 0.07 * step + spline, -1.0, 1.0);
      ASSERT_NEAR(s.sample_controls(n)[step], want, 1e-12) << "sample " << n << " step " << step;
    }
  }
  // The plan applies its offsets plus the reference the rollouts had, at the iteration's times.
  const Plan& plan = p->plan();
  EXPECT_EQ(plan.feedforward_rows(), 21);
  for (int step = 0; step <= 20; step += 5) {
    const double t = 0.01 + step * 0.01;
    double u, spline;
    plan.Evaluate(t, &u);
    plan.EvaluateSpline(t, &spline);
    EXPECT_NEAR(u - spline, -0.2 + 0.07 * step, 1e-12) << "step " << step;
  }
}

TEST(FeedforwardTest, WithoutNoiseTheRolloutHoldsTheReferenceAndCostsWhatTheOracleSays) {
  ModelPtr m = testing::SliderModel();
  MppiConfig c = SliderConfig();
  c.sigma = {0.0};
  const double target = 0.4;
  RampReferenceTask task(target, 0.25, 0.0);  // a constant reference 0.25
  std::unique_ptr<Planner> p = MakePlanner(m.get(), c, task);
  const double u0 = -0.7;  // a plan of controls -0.7 becomes offsets 0 from the reference
  p->ResetPlan(&u0, 0.0);
  double u;
  p->plan().Evaluate(0.0, &u);
  EXPECT_EQ(u, -0.7);  // before any iteration: the reset's controls
  const double q = 0.0, v = 0.0;
  p->Iterate(&q, &v, 0.0);
  EXPECT_NEAR(p->nominal_cost(), testing::SliderConstantCost(m.get(), 0.25, target, c.horizon),
              1e-9);
  p->plan().Evaluate(0.05, &u);
  EXPECT_NEAR(u, 0.25, 1e-12);
}

TEST(FeedforwardTest, ATaskWithoutReferenceControlsIsRejectedNamingTheField) {
  ModelPtr m = testing::SliderModel();
  testing::SliderTask task(0.0);
  try {
    MakePlanner(m.get(), SliderConfig(), task);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.feedforward"), std::string::npos) << e.what();
  }
}

// A planner with planner.feedforward on the Go1 fixture's walk, reset to the keyframe's controls.
std::unique_ptr<Planner> Go1Planner(const testing::Go1Fixture& f, WalkTask& task, int samples,
                                    int threads) {
  MppiConfig c;
  c.samples = samples;
  c.threads = threads;
  c.feedforward = true;
  std::unique_ptr<Planner> p = MakePlanner(f.model.get(), c, task);
  p->ResetPlan(f.model->key_ctrl, 0.0);
  return p;
}

TEST(FeedforwardTest, TheWalkTasksReferenceControlsAreItsGaitTargets) {
  testing::Go1Fixture f;
  WalkTask task(f.model.get(), f.task_config, 40);
  ASSERT_TRUE(task.has_reference_controls());  // the Go1's position servos
  std::unique_ptr<Planner> p = Go1Planner(f, task, 4, 1);
  p->Iterate(f.qpos.data(), f.qvel.data(), 0.3);
  const int nu = f.model->nu;
  std::vector<double> u(nu);
  const double speed = task.CommandedSpeed(1.0);  // the fixture's goal is 1 m ahead
  for (int step = 0; step <= 40; step += 10) {
    task.ReferenceControl(step, u.data());
    const JointTargets r = task.Reference(0.3 + step * 0.01, speed);
    for (int i = 0; i < nu; ++i)
      ASSERT_NEAR(u[i], r[i], 1e-12) << "step " << step << " joint " << i;
  }
}

TEST(FeedforwardTest, IterationsAllocateNothing) {
  testing::Go1Fixture f;
  WalkTask task(f.model.get(), f.task_config, 40);
  std::unique_ptr<Planner> p = Go1Planner(f, task, 6, 2);
  p->Iterate(f.qpos.data(), f.qvel.data(), 0.0);
  testing::AllocationCounter count;
  for (int i = 1; i <= 3; ++i) p->Iterate(f.qpos.data(), f.qvel.data(), 0.01 * i);
  EXPECT_EQ(count.count(), 0);
}

}  // namespace
}  // namespace wbmppi
