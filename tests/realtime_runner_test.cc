// Real-time mode: thread hand-over (run under TSan by scripts/sanitize.sh thread) and loop sanity.
// No upper bounds on time: how fast the planner runs depends on the machine.
#include "wbmppi/loop/realtime_runner.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "wbmppi/config/run_config.h"
#include "wbmppi/loop/planner_thread.h"
#include "wbmppi/loop/planning_stack.h"
#include "wbmppi/loop/triple_buffer.h"
#include "wbmppi/loop/wall_clock.h"

namespace wbmppi {
namespace {

TEST(TripleBufferTest, ReaderSeesOnlyWholeValuesInOrderAndTheLastOne) {
  struct Value {
    long a = 0, b = 0;  // always written equal; a torn read would show a != b
  };
  TripleBuffer<Value> buffer(Value{});
  constexpr long kLast = 200000;
  std::thread writer([&] {
    for (long i = 1; i <= kLast; ++i) {
      buffer.back().a = i;
      buffer.back().b = i;
      buffer.Publish();
    }
  });
  long seen = 0;
  while (seen < kLast) {
    if (!buffer.Fetch()) continue;
    const Value& v = buffer.front();
    ASSERT_EQ(v.a, v.b);
    ASSERT_GT(v.a, seen);  // strictly newer than anything seen before
    seen = v.a;
  }
  writer.join();
  EXPECT_EQ(seen, kLast);
  EXPECT_FALSE(buffer.Fetch());  // nothing new after the last value was taken
}

const std::string kWalk = std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml";

// Lower bounds only (a loaded machine may always be late, never early): step k is never
// released before k * dt after Start(), and a clock with a lag limit that stalled paces the
// following steps again instead of releasing them in a burst.
TEST(WallClockTest, NeverReleasesAStepEarlyAndRestartsAfterAStall) {
  using namespace std::chrono;
  const double dt = 0.002;
  WallClock clock(dt, 0.01);
  const auto t0 = steady_clock::now();  // before Start(): the origin is never earlier than t0
  clock.Start();
  for (long k = 1; k <= 10; ++k) {
    clock.WaitForStep(k);
    EXPECT_GE(duration<double>(steady_clock::now() - t0).count(), k * dt - 1e-6) << k;
  }
  std::this_thread::sleep_for(milliseconds(50));  // a stall far past the 10 ms limit
  clock.WaitForStep(11);                          // late: the schedule restarts here
  const auto resumed = steady_clock::now();
  for (long k = 12; k <= 16; ++k) clock.WaitForStep(k);
  EXPECT_GE(duration<double>(steady_clock::now() - resumed).count(), 5 * dt - 1e-6);
  EXPECT_GE(clock.Elapsed(), 16 * dt - 1e-6);  // measured from the restarted schedule's origin
}

TEST(PlannerThreadTest, PublishesExactlyThePlanThePlannerComputesFromTheNewestState) {
  // The thread's plan for a state must be bit for bit what the same planner computes from that
  // state synchronously (same seed, first iteration): the hand-over carries the planner's output.
  RunConfig config = LoadRunConfig(kWalk, {"planner.threads=1"});
  SimulatedPlant plant(PlantSetupOf(config));
  PlanningStack threaded = BuildPlanningStack(config, plant);
  PlanningStack reference = BuildPlanningStack(config, plant);
  StateSample x;
  x.time = plant.time();
  x.qpos.assign(plant.data()->qpos, plant.data()->qpos + plant.model()->nq);
  x.qvel.assign(plant.data()->qvel, plant.data()->qvel + plant.model()->nv);
  x.epoch = 0;  // idle until the state below is published
  PlannerThread thread(*threaded.planner, *threaded.task, config.planner.rate_hz, x);
  thread.Start();
  x.epoch = 1;
  thread.states().back() = x;
  thread.states().Publish();
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!thread.plans().Fetch() && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  thread.Stop();
  const PlanSample& p = thread.plans().front();
  ASSERT_GE(p.iteration, 0) << "no plan within 30 s";
  EXPECT_EQ(p.epoch, 1);
  // Every iteration of the thread planned from x (no newer state came): as many from x here.
  PlanSample expected(reference.planner->plan());
  for (long i = 0; i <= p.iteration; ++i)
    PlanStep(*reference.task, *reference.planner, x.qpos.data(), x.qvel.data(), x.time, &expected);
  const int values = p.plan.knots() * p.plan.nu();
  for (int i = 0; i < values; ++i)
    EXPECT_EQ(p.plan.knot_values()[i], expected.plan.knot_values()[i]);
  EXPECT_EQ(p.cost_nominal, expected.cost_nominal);
}

TEST(RealtimeRunnerTest, PlansAndStepsConcurrentlyOnTheWallClock) {
  // 4 s on the wall clock with the planner on one thread beside the plant thread. Only what holds
  // however busy the machine is, is asserted here (how far the walk gets depends on how many plans
  // reach the robot; the walk's goal is asserted in lock step, walk_closed_loop_test): plans cross
  // over, the plant keeps its clock, the run is scored over its whole duration.
  RunConfig config =
      LoadRunConfig(kWalk, {"run.duration_s=4", "planner.threads=1", "run.realtime=true"});
  RealtimeRunner runner(config);
  const RunSummary s = runner.Run();
  ASSERT_TRUE(s.realtime.has_value());
  // One iteration takes ~15 ms on one core here; 10 in 4 s leaves a factor of 25 for load and
  // sanitizer builds.
  EXPECT_GE(s.iterations, 10);
  EXPECT_GT(s.realtime->latency_ms_p50, 0.0);
  EXPECT_NEAR(s.sim_time_s, 4.0, 0.02);
  // The plant thread's step costs ~0.1 ms of its 2 ms: it keeps the wall clock within a factor
  // of 2 even with every core busy (a plant that fell behind would catch up, never run ahead).
  EXPECT_GT(s.realtime->realtime_factor, 0.5);
  EXPECT_LE(s.realtime->realtime_factor, 1.01);
}

TEST(RealtimeRunnerTest, AnIterationLongerThanTwoPeriodsLeavesTheControlStepsOnStalePlans) {
  // Each iteration waits 60 ms (6 periods at 100 Hz) before it plans. A step is fresh only if a
  // plan arrived since the step before, and each plan makes at most one step fresh: at least
  // control steps - iterations are stale. With the plant within a factor 2 of the wall clock
  // (asserted), 1 s of plant time is at most 2 s of wall time, so at most 2 / 0.06 + 1 = 34
  // plans: at least 65 of the 99 steps are stale, however busy the machine.
  RunConfig config = LoadRunConfig(kWalk, {"run.duration_s=1.0", "planner.threads=1",
                                           "run.realtime=true", "run.stop_on_fall=false"});
  ClosedLoop loop(config, LoopSettings{LoopClock::kWallClock});
  loop.planner_thread()->set_between_iterations(
      [] { std::this_thread::sleep_for(std::chrono::milliseconds(60)); });
  const RunSummary s = loop.Run();
  ASSERT_TRUE(s.realtime.has_value());
  EXPECT_GT(s.realtime->realtime_factor, 0.5);
  EXPECT_EQ(s.realtime->control_steps, 99);  // 1 s at 100 Hz, after the first
  EXPECT_GE(s.realtime->stale_plan_steps, s.realtime->control_steps - s.iterations);
  EXPECT_GE(s.realtime->stale_plan_steps, 65);
  EXPECT_EQ(loop.stale_steps(), s.realtime->stale_plan_steps);
}

TEST(RealtimeRunnerTest, EstimatorInTheLoopPlansFromTheEstimate) {
  RunConfig config = LoadRunConfig(kWalk, {"run.duration_s=1.0", "planner.threads=1",
                                           "run.realtime=true", "estimator.enabled=true"});
  RealtimeRunner runner(config);
  const RunSummary s = runner.Run();
  ASSERT_TRUE(s.estimation.has_value());
  EXPECT_LT(s.estimation->position_rms_m, 0.02);  // mocap noise 0.5 mm: the EKF tracks the truth
  EXPECT_FALSE(s.fell);
}

}  // namespace
}  // namespace wbmppi
