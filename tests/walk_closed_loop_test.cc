// The straight walk in closed loop (synchronous mode): the foundation's acceptance test.
#include <gtest/gtest.h>

#include "wbmppi/config/run_config.h"
#include "wbmppi/loop/sync_runner.h"

namespace wbmppi {
namespace {

// The walk's acceptance rule (README, Tasks): goal (1, 0) within 0.1 m in <= 4 s of simulated time,
// never falling (root above 0.15 m and upright). 4.5 s of simulated time also checks that the robot
// is still at the goal afterwards.
void ExpectWalksOneMetre(const std::vector<std::string>& sets) {
  std::vector<std::string> all = {"run.duration_s=4.5", "planner.threads=2"};
  all.insert(all.end(), sets.begin(), sets.end());
  SyncRunner runner(LoadRunConfig(std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml", all));
  const RunSummary s = runner.Run();
  EXPECT_FALSE(s.fell);
  ASSERT_TRUE(s.time_to_goal_s.has_value());
  EXPECT_LE(*s.time_to_goal_s, 4.0);
  EXPECT_LE(s.final_position_error_m, 0.1);
  EXPECT_GT(s.min_root_height_m, 0.15);
  EXPECT_TRUE(s.success);
  EXPECT_EQ(s.phases_reached, 3);  // standing phase at the goal
  ASSERT_TRUE(s.closed_loop_cost.has_value());
  // Against a baseline that does not plan: one noise-free sample keeps the start plan, so the
  // robot holds its home pose 1 m from the goal. Its closed-loop cost (same terms, same stages)
  // is dominated by the base_position term, 300 per metre per stage; walking to the goal must
  // cost well under half of it.
  std::vector<std::string> hold = all;
  hold.insert(hold.end(), {"planner.samples=1", "planner.sigma=[0]"});
  SyncRunner baseline(LoadRunConfig(std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml", hold));
  const RunSummary b = baseline.Run();
  ASSERT_TRUE(b.closed_loop_cost.has_value());
  EXPECT_GT(b.final_position_error_m, 0.9);  // the baseline really stood still
  EXPECT_LT(*s.closed_loop_cost, 0.5 * *b.closed_loop_cost)
      << "planned " << *s.closed_loop_cost << ", holding the home pose " << *b.closed_loop_cost;
}

TEST(WalkClosedLoopTest, AFallNeverScoresBelowARunThatStaysUp) {
  // The box climb: a 300 N lateral shove for 0.2 s (60 N s on a 12 kg robot) at 0.5 s knocks the
  // robot over at about 0.74 s; with stop_on_fall the run ends there. Summing only the stages it
  // ran gave 5.5e4, below the 2.2e5 of the clean 4 s climb (measured); now every stage it did not
  // run costs its fallen state's stage cost.
  const std::string walk = std::string(WBMPPI_SOURCE_DIR) + "/configs/box_climb.yaml";
  const std::vector<std::string> base = {"run.duration_s=4", "planner.threads=2",
                                         "run.stop_on_fall=true"};
  SyncRunner clean(LoadRunConfig(walk, base));
  const RunSummary c = clean.Run();
  std::vector<std::string> shove = base;
  shove.insert(shove.end(), {"run.push.enabled=true", "run.push.start_s=0.5",
                             "run.push.duration_s=0.2", "run.push.force=[0,300,0]"});
  SyncRunner pushed(LoadRunConfig(walk, shove));
  const RunSummary f = pushed.Run();
  ASSERT_FALSE(c.fell);
  ASSERT_TRUE(f.fell);
  EXPECT_LT(f.sim_time_s, 2.0);
  ASSERT_TRUE(c.closed_loop_cost && f.closed_loop_cost);
  EXPECT_GT(*f.closed_loop_cost, *c.closed_loop_cost);
}

TEST(WalkClosedLoopTest, ReachesOneMetreWithinFourSecondsWithoutFalling) {
  ExpectWalksOneMetre({});
}

// planner.feedforward: the knots are offsets from the trot's joint targets, which the plan then
// carries (tests/feedforward_test.cc). The same walk reaches its goal that way: 3.17 s, 0.022 m
// (seed 42, measured).
TEST(WalkClosedLoopTest, ReachesTheGoalPlanningOffsetsFromItsTrot) {
  RunConfig config =
      LoadRunConfig(std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml",
                    {"run.duration_s=4.5", "planner.threads=2", "planner.feedforward=true"});
  SyncRunner runner(config);
  const RunSummary s = runner.Run();
  EXPECT_FALSE(s.fell);
  ASSERT_TRUE(s.time_to_goal_s.has_value());
  EXPECT_LE(*s.time_to_goal_s, 4.0);
  EXPECT_LE(s.final_position_error_m, 0.1);
  EXPECT_TRUE(s.success);
}

// Sim-to-sim transfer: planning in MuJoCo, the plant in ODE (paper SS IV-F with Gazebo's engine).
TEST(WalkClosedLoopTest, WalksToTheGoalWithTheOdePlant) {
  ExpectWalksOneMetre({"plant.engine=ode"});
}

}  // namespace
}  // namespace wbmppi

namespace wbmppi {
namespace {

// Synchronous mode must not depend on the thread count: the plant trajectory is bitwise identical.
TEST(WalkClosedLoopTest, ClosedLoopIsIdenticalForOneAndTwoThreads) {
  std::vector<double> final_state[2];
  for (int threads : {1, 2}) {
    RunConfig config =
        LoadRunConfig(std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml",
                      {"run.duration_s=0.6", "planner.threads=" + std::to_string(threads)});
    SyncRunner runner(config);
    runner.Run();
    const mjData* d = runner.plant_data();
    auto& s = final_state[threads - 1];
    s.assign(d->qpos, d->qpos + runner.plant_model()->nq);
    s.insert(s.end(), d->qvel, d->qvel + runner.plant_model()->nv);
  }
  EXPECT_EQ(final_state[0], final_state[1]);
}

// A 30 N lateral shove for 0.1 s mid-walk (run.push) must not stop the robot from reaching the
// goal.
TEST(WalkClosedLoopTest, RecoversFromALateralPush) {
  RunConfig config =
      LoadRunConfig(std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml",
                    {"run.duration_s=4.5", "run.push.enabled=true", "run.push.start_s=1.5"});
  SyncRunner runner(config);
  const RunSummary s = runner.Run();
  EXPECT_FALSE(s.fell);
  EXPECT_TRUE(s.success);
}

}  // namespace
}  // namespace wbmppi

namespace wbmppi {
namespace {

// The straight walk planned from the EKF's estimate (mocap 100 Hz, IMU and encoders 500 Hz, default
// noise), scored against the truth: the goal is still reached and the estimate stays within the
// paper-level accuracy (1 cm, 1 degree, 0.1 m/s RMS).
TEST(WalkClosedLoopTest, WalksOnTheEstimatedState) {
  RunConfig config = LoadRunConfig(std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml",
                                   {"run.duration_s=4.5", "estimator.enabled=true"});
  SyncRunner runner(config);
  const RunSummary s = runner.Run();
  EXPECT_FALSE(s.fell);
  EXPECT_TRUE(s.success);
  ASSERT_TRUE(s.estimation.has_value());
  EXPECT_LE(s.estimation->position_rms_m, 0.01);
  EXPECT_LE(s.estimation->attitude_rms_deg, 1.0);
  EXPECT_LE(s.estimation->linear_velocity_rms_mps, 0.1);
}

}  // namespace
}  // namespace wbmppi
