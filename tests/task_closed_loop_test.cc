// Short closed-loop milestones for the paper's tasks (synchronous mode, default seed). Each
// threshold is a physical milestone well short of the full task, so that the test is quick and
// robust.
#include <gtest/gtest.h>

#include <cmath>

#include "wbmppi/config/run_config.h"
#include "wbmppi/loop/sync_runner.h"

namespace wbmppi {
namespace {

RunSummary RunFor(const std::string& config, std::vector<std::string> sets) {
  sets.push_back("planner.threads=2");
  SyncRunner runner(LoadRunConfig(std::string(WBMPPI_SOURCE_DIR) + "/configs/" + config, sets));
  return runner.Run();
}

TEST(TaskClosedLoopTest, BoxPushMovesTheBoxTowardItsTarget) {
  // The box starts 1.0 m from its target; within 4.5 s the robot must have pushed it >= 0.3 m
  // closer.
  const RunSummary s = RunFor("box_push_forward.yaml", {"run.duration_s=4.5"});
  EXPECT_FALSE(s.fell);
  ASSERT_TRUE(s.box_min_error_m.has_value());
  EXPECT_LE(*s.box_min_error_m, 1.0 - 0.3);
}

TEST(TaskClosedLoopTest, BoxPushToTheSideDiffersFromTheDefault) {
  // A target on the left (not a shipped layout) and a box 1.2 m ahead: the box must get >= 0.3 m
  // closer.
  const RunSummary s =
      RunFor("box_push_right.yaml",
             {"run.duration_s=5", "task.box_target=[2.2, 0.75]", "scene.box.position=[1.2, 0]"});
  EXPECT_FALSE(s.fell);
  ASSERT_TRUE(s.box_min_error_m.has_value());
  EXPECT_LE(*s.box_min_error_m, 1.25 - 0.3);
}

TEST(TaskClosedLoopTest, BoxClimbStandsOnTheBoxWithinFiveSeconds) {
  // Standing root height is 0.27 m; on flat ground the legs stretched straight reach about
  // 0.41 m, and with only the front feet on the 0.24 m box the pitched root's centre stays near
  // (0.27 + 0.51) / 2 = 0.39 m. Above 0.45 m (box_climb.yaml's require_height) the root stands
  // over the box with its feet on it: 0.24 m + 0.27 m = 0.51 m when all four are up.
  const RunSummary s = RunFor("box_climb.yaml", {"run.duration_s=5"});
  EXPECT_FALSE(s.fell);
  EXPECT_GT(s.max_height_m, 0.45);
}

TEST(TaskClosedLoopTest, RoughTerrainWalkMakesProgress) {
  // 5 s at 0.4 m/s over 5 cm bumps: at least 1.2 m of the 3 m covered, no fall.
  const RunSummary s = RunFor("rough.yaml", {"run.duration_s=5"});
  EXPECT_FALSE(s.fell);
  EXPECT_LT(s.final_position_error_m, 3.0 - 1.2);
}

TEST(TaskClosedLoopTest, StairsClimbAtLeastTwoSteps) {
  // Standing root height is 0.27 m; a root above 0.57 m stands over the second 0.15 m step or
  // higher: with the rear feet still on the floor (hips at most 0.42 m up) the root centre gets
  // there only past the 60 degree fall tilt.
  const RunSummary s = RunFor("stairs.yaml", {"run.duration_s=4"});
  EXPECT_FALSE(s.fell);
  EXPECT_GT(s.max_height_m, 0.57);
}

TEST(TaskClosedLoopTest, OctagonReachesItsFirstWaypoints) {
  // Stand, then (1, 0) and (2, 1) at 0.2 m/s: three phases complete within 10 s.
  const RunSummary s = RunFor("walk_octagon.yaml", {"run.duration_s=10"});
  EXPECT_FALSE(s.fell);
  EXPECT_GE(s.waypoints_reached, 3);
}

TEST(TaskClosedLoopTest, XQuadWalksToItsGoal) {
  // The second quadruped (49 kg, hind knees bending forwards) from configs/xquad_walk.yaml: the
  // 1 m goal reached within 0.1 m in 4 s (its eval's times to goal are 2.1-3.2 s), no fall.
  const RunSummary s = RunFor("xquad_walk.yaml", {"run.duration_s=4"});
  EXPECT_FALSE(s.fell);
  EXPECT_TRUE(s.time_to_goal_s.has_value());
  EXPECT_LT(s.final_position_error_m, 0.1);
}

TEST(TaskClosedLoopTest, HumanoidStandsThroughALateralShove) {
  // MuJoCo's humanoid behind joint PD servos (configs/humanoid_stand_pd.yaml): the 100 N, 0.1 s
  // shove at t = 1 s, then 1 s more. Standing, its torso is 1.285 m up; a fall takes it below
  // the config's 0.9 m, and a step that does not recover leaves it well past 0.3 m from its spot.
  const RunSummary s = RunFor("humanoid_stand_pd.yaml", {"run.duration_s=2"});
  EXPECT_FALSE(s.fell);
  EXPECT_GT(s.min_root_height_m, 1.2);
  EXPECT_LT(s.final_position_error_m, 0.3);
}

TEST(TaskClosedLoopTest, HumanoidWalksForwardPlanningOffsetsFromItsSixJointTrot) {
  // configs/humanoid_walk.yaml: 0.5 s standing, then the trot toward (1, 0) at 0.25 m/s with the
  // knots as offsets from the gait's joint targets (planner.feedforward). In 3.5 s it must have
  // covered at least 0.15 m of the metre without falling (measured: 0.31 m, torso never below
  // 1.214 m; 0.22 m at the stand's servo gains); standing in place leaves the goal 1 m away.
  const RunSummary s = RunFor("humanoid_walk.yaml", {"run.duration_s=3.5"});
  EXPECT_FALSE(s.fell);
  EXPECT_GT(s.min_root_height_m, 1.1);
  EXPECT_LT(s.final_position_error_m, 0.85);
}

TEST(TaskClosedLoopTest, HumanoidWalksToAGoalItWasNotTunedForAndStopsThere) {
  // configs/humanoid_walk.yaml with its goal moved from (1, 0) to (0.7, 0.3), a heading of 23
  // degrees: the trot until within 0.2 m, then stepping on the spot and the stand, whose own terms
  // (task.costs' phases) hold the spot. In 7 s every phase must be reached and the torso must end
  // within the config's 0.2 m success radius without a fall. Measured: the goal radius at 5.30 s,
  // all four phases, 0.141 m off at 7 s (at the stand's servo gains: 3.94 s, 0.100 m; with the
  // walk's former 0.1 m threshold and no stand terms, 3 of 4 phases by 7 s). Standing in place
  // stays 0.76 m away.
  std::vector<std::string> sets = {"run.duration_s=7"};
  for (int phase = 1; phase <= 3; ++phase)
    sets.push_back("task.goals[" + std::to_string(phase) + "].position=[0.7, 0.3, 1.285]");
  const RunSummary s = RunFor("humanoid_walk.yaml", sets);
  EXPECT_FALSE(s.fell);
  EXPECT_GT(s.min_root_height_m, 1.1);
  EXPECT_EQ(s.phases_reached, 4);
  EXPECT_LT(s.final_position_error_m, 0.2);
}

TEST(TaskClosedLoopTest, HumanoidTurnsOnTheSpotToAHeadingItWasNotTunedFor) {
  // configs/humanoid_turn.yaml turns left; here the turn is to the right, to a heading of -90
  // degrees, and the walk after it goes to (0, -0.5). The turn phase is reached only with the
  // torso's yaw within 10 degrees of -90 and within 0.3 m of where it began, and 0.5 s later the
  // walk phase starts (phases_reached 3). Measured: the yaw -86.9 degrees at 1.5 s, 0.14 m off the
  // spot, the walk phase from 1.67 s; 2.5 s leaves 0.8 s to spare. Standing in place never
  // reaches it.
  const RunSummary s =
      RunFor("humanoid_turn.yaml", {"run.duration_s=2.5", "task.goals[1].heading=-90",
                                    "task.goals[2].position=[0, -0.5, 1.285]"});
  EXPECT_FALSE(s.fell);
  EXPECT_GT(s.min_root_height_m, 1.1);
  EXPECT_GE(s.phases_reached, 3);
}

TEST(TaskClosedLoopTest, BallDribbleMovesTheBallTowardAGoalOffTheShippedLayout) {
  // configs/ball_dribble.yaml with the ball at (0.7, 0.2) and its goal at (2.2, 0.8), neither
  // shipped: 1.62 m apart. Within 10 s the robot must have brought the ball >= 0.5 m closer (it
  // rolls under the trunk, or is kicked aside, when the approach goes wrong) without a fall.
  const RunSummary s = RunFor(
      "ball_dribble.yaml", {"run.duration_s=10", "scene.objects[0].position=[0.7, 0.2]",
                            "task.box_target=[2.2, 0.8]", "run.predicates[0].target=[2.2, 0.8]"});
  EXPECT_FALSE(s.fell);
  ASSERT_TRUE(s.box_min_error_m.has_value());
  EXPECT_LE(*s.box_min_error_m, std::hypot(1.5, 0.6) - 0.5);
}

TEST(TaskClosedLoopTest, TheEstimatePlansWithTheScenesObjectWhateverItsName) {
  // The dribble planned from the EKF's estimate: the ball (task.box_body: ball, not the default
  // box) is in the estimate from its mocap. In these 3 s the robot kicks it at 2 s to 2.3 m/s, so
  // a ball left where it started (or no object in the estimate at all) would be off by about 1 m/s
  // and half a metre RMS. Measured: 4.8 mm (the mocap's 2 mm noise, and the position held between
  // its 100 Hz samples while the ball rolls at up to 2.3 m/s) and 0.20 m/s (differencing lags the
  // kick by a few samples); the bounds are about twice those.
  const RunSummary s = RunFor("ball_dribble.yaml", {"run.duration_s=3", "estimator.enabled=true"});
  EXPECT_FALSE(s.fell);
  ASSERT_TRUE(s.estimation.has_value());
  ASSERT_TRUE(s.estimation->has_object);
  EXPECT_LT(s.estimation->object_position_rms_m, 0.01);
  EXPECT_LT(s.estimation->object_velocity_rms_mps, 0.4);
}

TEST(TaskClosedLoopTest, HumanoidHoldsItsHandAtATargetItWasNotTunedFor) {
  // configs/humanoid_reach.yaml with another target, low and to the right (0.3, -0.35, 1.05):
  // 0.35 m from where the hand starts. The task's own predicates decide: the hand within 0.05 m
  // of it for 1 s without a break, in 2.5 s, and no fall.
  const RunSummary s =
      RunFor("humanoid_reach.yaml",
             {"run.duration_s=2.5", "planner.seed=3", "task.costs[7].target=[0.3, -0.35, 1.05]",
              "run.predicates[0].target=[0.3, -0.35, 1.05]"});
  ASSERT_EQ(s.predicates.size(), 2u);
  EXPECT_TRUE(s.predicates[0].value) << "held " << s.predicates[0].measure << " s";
  EXPECT_TRUE(s.predicates[1].value);
  EXPECT_TRUE(s.success);
  ASSERT_TRUE(s.time_to_goal_s.has_value());
  EXPECT_GE(*s.time_to_goal_s, 1.0);  // a hold of 1 s cannot complete sooner
}

TEST(TaskClosedLoopTest, AFixedBaseArmPushesAHeavierBlockAlongALineItWasNotTunedFor) {
  // configs/arm_push.yaml (the block 0.25 m sideways) with another layout: a 0.3 kg block (the
  // shipped one is 0.1 kg) with more table friction, pushed 0.25 m diagonally, away from the base
  // and to the left. The task's own predicate decides: the block within 0.03 m of its target at
  // the end of 4 s (the shipped layout's eval reaches it in about 1 s).
  const RunSummary s =
      RunFor("arm_push.yaml",
             {"run.duration_s=4", "scene.objects[0].position=[0.35, 0.2]",
              "scene.objects[0].mass=0.3", "scene.objects[0].friction=0.7",
              "task.manipulation.target=[0.55, 0.35]", "run.predicates[0].target=[0.55, 0.35]"});
  ASSERT_EQ(s.predicates.size(), 1u);
  EXPECT_TRUE(s.predicates[0].value) << "block " << s.predicates[0].measure << " m from target";
  EXPECT_TRUE(s.success);
  EXPECT_FALSE(s.fell);
  ASSERT_TRUE(s.box_min_error_m.has_value()) << "the plant tracks the task's object";
}

}  // namespace
}  // namespace wbmppi
