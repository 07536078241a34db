// The straight walk in closed loop (synchronous mode): the foundation's acceptance test.
#include <gtest/gtest.h>

#include "wbmppi/config/run_config.h"
#include "wbmppi/sim/sync_runner.h"

namespace wbmppi {
namespace {

// SPEC S12: goal (1, 0) within 0.1 m in <= 4 s of simulated time, never falling (trunk above 0.15 m
// and upright). 4.5 s of simulated time also checks that the robot is still at the goal afterwards.
void ExpectWalksOneMetre(const std::vector<std::string>& sets) {
  std::vector<std::string> all = {"run.duration_s=4.5", "planner.threads=2"};
  all.insert(all.end(), sets.begin(), sets.end());
  SyncRunner runner(LoadRunConfig(std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml", all));
  const RunSummary s = runner.Run();
  EXPECT_FALSE(s.fell);
  ASSERT_TRUE(s.time_to_goal_s.has_value());
  EXPECT_LE(*s.time_to_goal_s, 4.0);
  EXPECT_LE(s.final_position_error_m, 0.1);
  EXPECT_GT(s.min_trunk_height_m, 0.15);
  EXPECT_TRUE(s.success);
  EXPECT_EQ(s.phases_reached, 3);  // standing phase at the goal
  ASSERT_TRUE(s.closed_loop_cost.has_value());
  EXPECT_GT(*s.closed_loop_cost, 0);
}

TEST(WalkClosedLoopTest, ReachesOneMetreWithinFourSecondsWithoutFalling) {
  ExpectWalksOneMetre({});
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
