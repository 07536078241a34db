// planner.time_budget: a wall-clock deadline on an iteration's rollouts. A rollout that would end
// after it is not started and is excluded from the update; the nominal always runs. Checked
// against exact oracles: a passed deadline leaves the nominal alone, which is what a one-sample
// planner computes; no deadline or a far one changes nothing, bit for bit; lock step never sets
// one. The real-time test asserts only what holds however busy the machine is.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <vector>

#include "alloc_counter.h"
#include "test_models.h"
#include "wbmppi/config/run_config.h"
#include "wbmppi/loop/closed_loop.h"
#include "wbmppi/loop/sync_runner.h"
#include "wbmppi/planner/mppi_planner.h"
#include "wbmppi/task/walk_task.h"

namespace wbmppi {
namespace {

using Clock = std::chrono::steady_clock;
using testing::AllocationCounter;
using testing::Go1Fixture;

std::vector<double> Knots(const Plan& p) {
  return std::vector<double>(p.knot_values(), p.knot_values() + p.knots() * p.nu());
}

MppiConfig Config(int samples) {
  MppiConfig c;
  c.samples = samples;
  c.threads = 2;
  return c;
}

// Two MPPI planners on the Go1's walk, each with its own task, both reset to the home pose.
struct TwoPlanners {
  Go1Fixture f;
  WalkTask task_a{f.model.get(), f.task_config, 40}, task_b{f.model.get(), f.task_config, 40};
  MppiPlanner a, b;
  TwoPlanners(int samples_a, int samples_b)
      : a(f.model.get(), Config(samples_a), task_a), b(f.model.get(), Config(samples_b), task_b) {
    a.ResetPlan(f.model->key_ctrl, 0.0);
    b.ResetPlan(f.model->key_ctrl, 0.0);
  }
};

TEST(TimeBudgetTest, APassedDeadlineRunsTheNominalAloneWhichIsWhatOneSampleComputes) {
  TwoPlanners p(16, 1);
  MppiPlanner& cut = p.a;
  MppiPlanner& one = p.b;
  const Go1Fixture& f = p.f;
  for (int i = 0; i < 3; ++i) {
    cut.set_deadline(Clock::now() - std::chrono::seconds(1));
    cut.Iterate(f.qpos.data(), f.qvel.data(), 0.01 * i);
    one.Iterate(f.qpos.data(), f.qvel.data(), 0.01 * i);
    EXPECT_EQ(cut.samples_not_run(), 15);
    EXPECT_EQ(cut.samples_planned(), 16);
    EXPECT_EQ(cut.sample_diverged()[0], 0);
    for (int n = 1; n < 16; ++n) {
      EXPECT_EQ(cut.sample_diverged()[n], RolloutEngine::kNotRun) << n;
      EXPECT_EQ(cut.sample_costs()[n], cut.config().divergence_cost) << n;
      EXPECT_EQ(cut.sample_weights()[n], 0.0) << n;
    }
    // Weight 1 on the noise-free nominal: the plan stays the warm-started one, as with N = 1.
    EXPECT_EQ(Knots(cut.plan()), Knots(one.plan())) << i;  // bitwise
    EXPECT_EQ(cut.nominal_cost(), one.nominal_cost()) << i;
  }
}

TEST(TimeBudgetTest, NoDeadlineOrAFarOneRunsEverySampleBitForBit) {
  TwoPlanners p(16, 16);
  MppiPlanner& far = p.a;
  MppiPlanner& none = p.b;
  const Go1Fixture& f = p.f;
  far.set_deadline(Clock::now() - std::chrono::seconds(1));
  far.Iterate(f.qpos.data(), f.qvel.data(), 0.0);  // cut to the nominal
  none.Iterate(f.qpos.data(), f.qvel.data(), 0.0);
  none.ResetPlan(f.model->key_ctrl, 0.0);  // both restart from the same plan
  far.ResetPlan(f.model->key_ctrl, 0.0);
  for (int i = 1; i <= 4; ++i) {
    // A deadline an hour away, then none at all (the default again).
    far.set_deadline(i % 2 ? Clock::now() + std::chrono::hours(1) : Clock::time_point::max());
    far.Iterate(f.qpos.data(), f.qvel.data(), 0.01 * i);
    none.Iterate(f.qpos.data(), f.qvel.data(), 0.01 * i);
    EXPECT_EQ(far.samples_not_run(), 0) << i;
    EXPECT_EQ(none.samples_not_run(), 0) << i;
    EXPECT_EQ(far.sample_costs(), none.sample_costs()) << i;
    EXPECT_EQ(Knots(far.plan()), Knots(none.plan())) << i;
  }
}

TEST(TimeBudgetTest, RobustEachRunsTheNominalInEveryModelAndCountsCells) {
  Go1Fixture f;
  const std::vector<const mjModel*> models(3, f.model.get());
  MppiConfig c = Config(8);
  c.robust.models = 3;
  c.robust.mode = RobustMode::kEach;
  WalkTask task_a(f.model.get(), f.task_config, 40), task_b(f.model.get(), f.task_config, 40);
  std::unique_ptr<Planner> cut = MakePlanner(f.model.get(), c, task_a, models);
  std::unique_ptr<Planner> full = MakePlanner(f.model.get(), c, task_b, models);
  cut->ResetPlan(f.model->key_ctrl, 0.0);
  full->ResetPlan(f.model->key_ctrl, 0.0);
  cut->set_deadline(Clock::now() - std::chrono::seconds(1));
  cut->Iterate(f.qpos.data(), f.qvel.data(), 0.0);
  full->Iterate(f.qpos.data(), f.qvel.data(), 0.0);
  EXPECT_EQ(cut->samples_not_run(), 7 * 3);
  EXPECT_EQ(cut->samples_planned(), 8 * 3);
  EXPECT_EQ(full->samples_not_run(), 0);
  // The nominal's aggregate over its three models is the uncut planner's.
  EXPECT_EQ(cut->nominal_cost(), full->nominal_cost());
}

TEST(TimeBudgetTest, AnIterationWithADeadlineAllocatesNothing) {
  Go1Fixture f;
  WalkTask task(f.model.get(), f.task_config, 40);
  MppiPlanner planner(f.model.get(), Config(30), task);
  planner.ResetPlan(f.model->key_ctrl, 0.0);
  planner.set_deadline(Clock::now() + std::chrono::milliseconds(2));
  planner.Iterate(f.qpos.data(), f.qvel.data(), 0.0);  // warm-up
  long allocations = 0;
  {
    AllocationCounter counter;
    for (int i = 1; i <= 5; ++i) {
      planner.set_deadline(Clock::now() + std::chrono::milliseconds(i % 2 ? 2 : 0));
      planner.Iterate(f.qpos.data(), f.qvel.data(), 0.01 * i);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
}

const std::string kWalk = std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml";

TEST(TimeBudgetTest, OnTheWallClockABudgetNoRolloutFitsRunsTheNominalAloneEveryIteration) {
  // 0.001 of the 10 ms period is 10 us; one rollout of the walk (40 steps of about 20 us each on
  // this machine, more under load or a sanitizer) never fits, so from its first rollout on every
  // iteration runs sample 0 alone, however busy the machine.
  RunConfig config =
      LoadRunConfig(kWalk, {"run.duration_s=0.5", "planner.threads=1", "run.realtime=true",
                            "run.stop_on_fall=false", "planner.time_budget=0.001"});
  ClosedLoop loop(config, LoopSettings{LoopClock::kWallClock});
  const RunSummary s = loop.Run();
  ASSERT_TRUE(s.realtime.has_value());
  ASSERT_GT(s.iterations, 0);
  const long samples = config.planner.samples;
  EXPECT_EQ(s.realtime->samples_planned, s.iterations * samples);
  EXPECT_EQ(s.realtime->samples_not_run, s.iterations * (samples - 1));
  EXPECT_EQ(s.realtime->cut_iterations, s.iterations);
  EXPECT_NEAR(s.realtime->samples_not_run_fraction(), (samples - 1.0) / samples, 1e-12);
}

TEST(TimeBudgetTest, LockStepIgnoresTheBudget) {
  // Synchronous results never depend on the machine's speed: the same run with and without a
  // budget no rollout could meet.
  const std::vector<std::string> base = {"run.duration_s=0.3", "planner.threads=2"};
  std::vector<std::string> budget = base;
  budget.push_back("planner.time_budget=0.001");
  const RunSummary a = SyncRunner(LoadRunConfig(kWalk, base)).Run();
  const RunSummary b = SyncRunner(LoadRunConfig(kWalk, budget)).Run();
  EXPECT_FALSE(b.realtime.has_value());
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.closed_loop_cost, b.closed_loop_cost);
  EXPECT_EQ(a.final_position_error_m, b.final_position_error_m);
}

}  // namespace
}  // namespace wbmppi
