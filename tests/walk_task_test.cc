#include "wbmppi/task/walk_task.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "alloc_counter.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/config/run_config.h"
#include "wbmppi/loop/planning_stack.h"
#include "wbmppi/plant/mujoco_model.h"
#include "wbmppi/plant/scene.h"
#include "wbmppi/task/goal_sequence.h"

namespace wbmppi {
namespace {

ModelPtr Go1() {
  return LoadModel(std::string(WBMPPI_SOURCE_DIR) + "/models/go1/flat_planner.xml", "planner");
}

WalkCostTerm Term(WalkResidual r, Norm n, double w, std::vector<double> s = {}) {
  WalkCostTerm t;
  t.residual = r;
  t.norm = n;
  t.weight = w;
  t.scale = std::move(s);
  return t;
}

// A terrain-aware walk task config with one trot phase toward `goal` at `speed` [m/s].
WalkTaskConfig TerrainTrot(std::array<double, 3> goal, double speed, double lookahead) {
  WalkTaskConfig c;
  c.gait.terrain_aware = true;
  c.gait.terrain_lookahead = lookahead;
  GoalPhase g;
  g.gait = GaitKind::kTrot;
  g.speed = speed;
  g.position = {goal[0], goal[1], goal[2]};
  c.goals = {g};
  return c;
}

TEST(NormTest, HandValues) {
  const double r[2] = {3.0, -4.0};
  const double s[2] = {2.0, 0.5};
  EXPECT_DOUBLE_EQ(ApplyNorm(Norm::kQuadratic, r, s, 2, 0), 2 * 9 + 0.5 * 16);
  EXPECT_DOUBLE_EQ(ApplyNorm(Norm::kL1, r, s, 2, 0), 2 * 3 + 0.5 * 4);
  EXPECT_NEAR(ApplyNorm(Norm::kSmoothL1, r, nullptr, 2, 1.0),
              (std::sqrt(10.) - 1) + (std::sqrt(17.) - 1), 1e-12);
}

TEST(GoalSequenceTest, AdvancesAfterReachAndDwell) {
  GoalPhase a, b, c;
  a.position = {0, 0, 0.27};
  a.dwell_s = 0.5;
  b.position = {1, 0, 0.27};
  b.threshold = 0.1;
  c.position = {1, 0, 0.27};
  GoalSequence s({a, b, c});
  const double p0[3] = {0.05, 0, 0.27};
  s.Update(p0, nullptr, 0.0);
  EXPECT_EQ(s.index(), 0);  // reached at t = 0, dwelling
  s.Update(p0, nullptr, 0.49);
  EXPECT_EQ(s.index(), 0);
  s.Update(p0, nullptr, 0.5);
  EXPECT_EQ(s.index(), 1);
  const double p1[3] = {0.85, 0, 0.27};
  s.Update(p1, nullptr, 1.0);
  EXPECT_EQ(s.index(), 1);  // 0.15 m away, threshold 0.1
  const double p2[3] = {0.95, 0.0, 0.27};
  s.Update(p2, nullptr, 1.1);
  EXPECT_EQ(s.index(), 2);  // no dwell
  s.Update(p2, nullptr, 100.0);
  EXPECT_EQ(s.index(), 2);  // the last phase never ends
}

struct Fixture {
  ModelPtr m = Go1();
  DataPtr d{mj_makeData(m.get())};
  Fixture() {
    mj_resetDataKeyframe(m.get(), d.get(), 0);
    mj_forward(m.get(), d.get());
  }
};

WalkTaskConfig OneTerm(WalkTaskConfig c, WalkCostTerm t) {
  c.costs = {t};
  return c;
}

TEST(WalkTaskTest, BasePositionL1WithScales) {
  Fixture f;
  WalkTaskConfig c;
  GoalPhase g;
  g.position = {1.0, -0.5, 0.3};
  c.goals = {g};
  WalkTask task(f.m.get(),
                OneTerm(c, Term(WalkResidual::kBasePosition, Norm::kL1, 2.0, {300, 300, 500})), 40);
  task.BeginIteration(f.m.get(), f.d.get(), 0.0, 40, 0.01);
  const double expected = 2.0 * (300 * 1.0 + 300 * 0.5 + 500 * std::abs(0.27 - 0.3));
  EXPECT_NEAR(task.StageCost(f.m.get(), f.d.get(), 1), expected, 1e-9);
}

TEST(WalkTaskTest, ATermWithPhasesCountsOnlyInThosePhases) {
  // Two phases with the same goal; the second term (10x the first) counts in phase 1 only, so the
  // cost there is 11x phase 0's.
  Fixture f;
  WalkTaskConfig c;
  GoalPhase g;
  g.position = {1.0, -0.5, 0.3};
  c.goals = {g, g};
  WalkCostTerm late = Term(WalkResidual::kBasePosition, Norm::kQuadratic, 10.0);
  late.phases = {1};
  c.costs = {Term(WalkResidual::kBasePosition, Norm::kQuadratic, 1.0), late};
  WalkTask task(f.m.get(), c, 40);
  task.BeginIteration(f.m.get(), f.d.get(), 0.0, 40, 0.01);
  const double first = task.StageCost(f.m.get(), f.d.get(), 1);
  EXPECT_NEAR(first, 1.0 + 0.25 + (0.27 - 0.3) * (0.27 - 0.3), 1e-9);
  task.mutable_goals().Jump(1);
  task.BeginIteration(f.m.get(), f.d.get(), 0.01, 40, 0.01);
  EXPECT_NEAR(task.StageCost(f.m.get(), f.d.get(), 1), 11 * first, 1e-9);

  late.phases = {0, 2};
  c.costs[1] = late;
  try {
    WalkTask bad(f.m.get(), c, 40);
    FAIL() << "a term in a phase that does not exist was accepted";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("task.costs[1].phases': phase 2 does not exist"), std::string::npos) << msg;
    EXPECT_NE(msg.find("allowed 0 to 1"), std::string::npos) << msg;
  }
  late.phases = {-1};  // a config built in code, past the YAML reader's range check
  c.costs[1] = late;
  EXPECT_THROW(WalkTask(f.m.get(), c, 40), ConfigError);
}

TEST(GoalSequenceTest, ANavigationGoalWalksThereAndStandsWhateverThePhase) {
  // stand at the origin, trot to (1, 0), stand there: the walk's phases.
  auto walk = [] {
    GoalPhase stand0, trot, stand1;
    stand0.position = {0, 0, 0.27};
    stand0.dwell_s = 0.3;
    trot.position = {1, 0, 0.27};
    trot.gait = GaitKind::kTrot;
    trot.threshold = 0.05;
    stand1.position = {1, 0, 0.27};
    return GoalSequence({stand0, trot, stand1});
  };
  // During the first stand: the trot becomes current, it and the final stand go to the goal.
  GoalSequence a = walk();
  a.Navigate(0.5, 0.5);
  EXPECT_EQ(a.index(), 1);
  for (int i = 1; i < 3; ++i) {
    EXPECT_EQ(a.phases()[i].position[0], 0.5) << i;
    EXPECT_EQ(a.phases()[i].position[1], 0.5) << i;
    EXPECT_EQ(a.phases()[i].position[2], 0.27) << i;  // height kept
  }
  EXPECT_EQ(a.phases()[0].position[0], 0.0);  // a phase already left keeps its goal
  // Standing at the end: back to the trot, which walks to the new goal, then the stand.
  GoalSequence b = walk();
  b.Jump(2);
  b.Navigate(-1, 2);
  EXPECT_EQ(b.index(), 1);
  EXPECT_EQ(b.phases()[2].position[1], 2.0);
  const double there[3] = {-1.02, 2.0, 0.27};
  b.Update(there, nullptr, 5.0);
  EXPECT_EQ(b.index(), 2);  // reached: standing at the goal
  // No walking phase at all: only the position moves.
  GoalPhase only;
  GoalSequence c({only});
  c.Navigate(3, 4);
  EXPECT_EQ(c.index(), 0);
  EXPECT_EQ(c.phases()[0].position[0], 3.0);
}

TEST(WalkTaskTest, OrientationFacesTheGoal) {
  Fixture f;
  WalkTaskConfig c;
  GoalPhase g;
  g.position = {0.0, 2.0, 0.27};  // straight left: yaw reference +90 degrees
  c.goals = {g};
  WalkTask task(f.m.get(), OneTerm(c, Term(WalkResidual::kOrientation, Norm::kQuadratic, 1.0)), 40);
  task.BeginIteration(f.m.get(), f.d.get(), 0.0, 40, 0.01);
  const auto q = task.attitude_reference();
  EXPECT_NEAR(2 * std::atan2(q[3], q[0]), M_PI / 2, 1e-9);
  // The robot faces +x: 1 - |<q, q_ref>| = 1 - cos(45 deg).
  const double r = 1 - std::cos(M_PI / 4);
  EXPECT_NEAR(task.StageCost(f.m.get(), f.d.get(), 1), r * r, 1e-9);
}

TEST(WalkTaskTest, AHeadingPhaseFacesItsHeadingWhereverTheGoalIs) {
  // The goal straight ahead at 2 m (its direction: yaw 0), the phase's heading -120 degrees: the
  // orientation reference is the heading, standing or trotting.
  Fixture f;
  for (GaitKind gait : {GaitKind::kStand, GaitKind::kTrot}) {
    WalkTaskConfig c;
    GoalPhase g;
    g.position = {2.0, 0.0, 0.27};
    g.gait = gait;
    g.face = Facing::kHeading;
    g.heading = -120;
    c.goals = {g};
    c.stand_holds_yaw = true;
    WalkTask task(f.m.get(), OneTerm(c, Term(WalkResidual::kOrientation, Norm::kQuadratic, 1.0)),
                  40);
    task.BeginIteration(f.m.get(), f.d.get(), 0.0, 40, 0.01);
    const auto q = task.attitude_reference();
    EXPECT_NEAR(2 * std::atan2(q[3], q[0]), -120 * M_PI / 180, 1e-9);
    // The robot faces +x: 1 - |<q, q_ref>| = 1 - cos(60 deg).
    const double r = 1 - std::cos(M_PI / 3);
    EXPECT_NEAR(task.StageCost(f.m.get(), f.d.get(), 1), r * r, 1e-9);
  }
}

// A walk config with one trot phase toward (5, 0) at 0.4 m/s.
WalkTaskConfig TrotAlongX() {
  WalkTaskConfig c;
  GoalPhase g;
  g.gait = GaitKind::kTrot;
  g.speed = 0.4;
  g.position = {5.0, 0.0, 0.27};
  c.goals = {g};
  return c;
}

// The joint-reference term of `c` at step 5 of an iteration begun at 0.2 s (first), and the same
// term computed from the gait's targets for legs stepping at `leg_speed` [m/s] (second).
std::pair<double, double> JointTermAndExpected(const Fixture& f, const WalkTaskConfig& c,
                                               double leg_speed) {
  WalkTask task(f.m.get(), OneTerm(c, Term(WalkResidual::kJointPosition, Norm::kQuadratic, 1.0)),
                40);
  task.BeginIteration(f.m.get(), f.d.get(), 0.2, 40, 0.01);
  const auto ref = task.gait().Targets(0.2 + 0.05, leg_speed);
  double expected = 0;
  for (int i = 0; i < 12; ++i) expected += std::pow(f.d->qpos[7 + i] - ref[i], 2);
  return {task.StageCost(f.m.get(), f.d.get(), 5), expected};
}

TEST(WalkTaskTest, JointReferenceFollowsTheGaitAndEffortIsThePdTorque) {
  Fixture f;
  const WalkTaskConfig c = TrotAlongX();
  const auto [term, expected] = JointTermAndExpected(f, c, 0.4);
  EXPECT_NEAR(term, expected, 1e-12);

  WalkTask effort(f.m.get(), OneTerm(c, Term(WalkResidual::kEffort, Norm::kQuadratic, 1.0)), 40);
  effort.BeginIteration(f.m.get(), f.d.get(), 0.0, 40, 0.01);
  f.d->qvel[6] = 1.0;  // FR hip
  f.d->ctrl[0] = 0.1;
  double e = 0;
  for (int i = 0; i < 12; ++i) {
    const double tau = 55 * (f.d->ctrl[i] - f.d->qpos[7 + i]) - 3 * f.d->qvel[6 + i];
    e += tau * tau;
  }
  EXPECT_NEAR(effort.StageCost(f.m.get(), f.d.get(), 1), e, 1e-9);
}

// task.gait.speed_feedback: the legs step for v_cmd + k (v - v_cmd), v the root's measured
// forward speed; k = 1 steps for the measured speed alone, whatever was commanded.
TEST(WalkTaskTest, SpeedFeedbackStepsForTheMeasuredSpeed) {
  Fixture f;
  WalkTaskConfig c = TrotAlongX();  // commanded 0.4 m/s
  f.d->qvel[0] = 0.7;               // the root moves at 0.7 m/s along +x, its heading
  for (double k : {0.0, 0.5, 1.0}) {
    c.gait.speed_feedback = k;
    const auto [term, expected] = JointTermAndExpected(f, c, 0.4 + k * (0.7 - 0.4));
    EXPECT_NEAR(term, expected, 1e-12) << k;
  }
}

// task.step_toward_goal: the commanded velocity points at the goal in the root's frame. A goal
// straight to the left of a robot facing +x (held heading) gives no forward stride and a lateral
// one at the commanded speed; forward_velocity then tracks 0 and body_velocity's lateral part the
// commanded speed. gait.lateral_feedback adds k (v_y - v_y,cmd) to the lateral stepping speed.
TEST(WalkTaskTest, StepTowardGoalCommandsTheGoalsDirectionInTheRootsFrame) {
  Fixture f;
  WalkTaskConfig c;
  GoalPhase g;
  g.gait = GaitKind::kTrot;
  g.speed = 0.4;
  g.position = {0.0, 1.5, 0.27};  // the keyframe's root is at the origin, facing +x
  c.goals = {g};
  c.face_goal_distance = 5;  // hold the heading
  c.step_toward_goal = true;
  f.d->qvel[1] = 0.1;  // moving left at 0.1 m/s
  for (double k : {0.0, 2.0}) {
    c.gait.lateral_feedback = k;
    const double lateral = 0.4 + k * (0.1 - 0.4);
    WalkTask task(f.m.get(), c, 40);
    task.BeginIteration(f.m.get(), f.d.get(), 0.2, 40, 0.01);
    double u[12];
    task.ReferenceControl(5, u);
    const JointTargets want = task.gait().Targets(0.25, 0.0, nullptr, 0.0, lateral);
    const JointTargets in_place = task.gait().Targets(0.25, 0.0);
    double moved = 0;
    for (int i = 0; i < 12; ++i) {
      EXPECT_NEAR(u[i], want[i], 1e-12) << "k " << k << " joint " << i;
      moved += std::abs(want[i] - in_place[i]);
    }
    EXPECT_GT(moved, 0.01) << "the lateral stride moves the abduction joints";
  }
  c.gait.lateral_feedback = 0;
  WalkTask fwd(f.m.get(), OneTerm(c, Term(WalkResidual::kForwardVelocity, Norm::kQuadratic, 1.0)),
               40);
  fwd.BeginIteration(f.m.get(), f.d.get(), 0.0, 40, 0.01);
  f.d->qvel[0] = 0.3;
  EXPECT_NEAR(fwd.StageCost(f.m.get(), f.d.get(), 1), 0.3 * 0.3, 1e-9);  // target 0, not 0.4
  WalkTask body(f.m.get(), OneTerm(c, Term(WalkResidual::kBodyVelocity, Norm::kQuadratic, 1.0)),
                40);
  f.d->qvel[0] = 0;
  body.BeginIteration(f.m.get(), f.d.get(), 0.0, 40, 0.01);
  EXPECT_NEAR(body.StageCost(f.m.get(), f.d.get(), 1), (0.1 - 0.4) * (0.1 - 0.4), 1e-9);
}

// task.gait.turn_gain: trot phases turn at turn_gain x the heading error, at most
// max_turn_rate. A Go1 leg has no hip rotation hinge, so its reference does not turn; the rate
// reaches the gait all the same (WalkTask::Reference, the reference the planner was given).
TEST(WalkTaskTest, TurnGainTurnsTowardTheHeadingReferenceAtABoundedRate) {
  Fixture f;
  WalkTaskConfig c = TrotAlongX();
  c.goals[0].position = {0.0, 5.0, 0.27};  // to the left: heading reference +90 degrees
  c.gait.turn_gain = 0.2;
  c.gait.max_turn_rate = 0.25;
  WalkTask task(f.m.get(), c, 40);
  task.BeginIteration(f.m.get(), f.d.get(), 0.2, 40, 0.01);
  const double rate = std::min(0.2 * M_PI / 2, 0.25);
  const JointTargets want = task.gait().Targets(0.25, 0.4, nullptr, 0.0, 0.0, rate);
  const JointTargets got = task.Reference(0.25, 0.4);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(got[i], want[i]) << i;
  for (int leg = 0; leg < 4; ++leg) EXPECT_EQ(task.gait().leg(leg).hip_yaw, -1);
}

TEST(WalkTaskTest, SpeedRampsDownNearTheGoal) {
  Fixture f;
  WalkTaskConfig c;
  c.slowdown_distance = 0.4;
  GoalPhase g;
  g.gait = GaitKind::kTrot;
  g.speed = 0.4;
  c.goals = {g};
  WalkTask task(f.m.get(), c, 40);
  EXPECT_DOUBLE_EQ(task.CommandedSpeed(1.0), 0.4);
  EXPECT_DOUBLE_EQ(task.CommandedSpeed(0.2), 0.2);
  EXPECT_DOUBLE_EQ(task.CommandedSpeed(0.0), 0.0);
}

TEST(WalkTaskTest, NoAllocationInBeginIterationOrStageCost) {
  Fixture f;
  const WalkTaskConfig config;
  WalkTask task(f.m.get(), config, 40);
  task.BeginIteration(f.m.get(), f.d.get(), 0.0, 40, 0.01);
  testing::AllocationCounter counter;
  double sum = 0;
  task.BeginIteration(f.m.get(), f.d.get(), 0.01, 40, 0.01);
  for (int k = 1; k <= 40; ++k) sum += task.StageCost(f.m.get(), f.d.get(), k);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(WalkTaskTest, RejectsModelsWithoutTheTrunkOrTwelveServos) {
  Fixture f;
  WalkTaskConfig c;
  RobotConfig r;
  r.root_body = "no_such_body";
  EXPECT_THROW(WalkTask(f.m.get(), c, 40, r), ConfigError);
}

}  // namespace
}  // namespace wbmppi

namespace wbmppi {
namespace {

TEST(GoalSequenceTest, BoxTargetsOffsetsAndHold) {
  GoalPhase approach, push, hold;
  approach.target = GoalTarget::kBox;
  approach.box_offset = 0.5;
  approach.threshold = 0.1;
  push.target = GoalTarget::kBox;
  push.done_when = DoneWhen::kBox;
  push.threshold = 0.3;
  hold.target = GoalTarget::kHold;
  GoalSequence s({approach, push, hold}, {1.0, 1.0});
  const double box[3] = {1.0, 0.0, 0.18};
  // Approach point: 0.5 m behind the box on the line box -> target (+y), i.e. (1, -0.5).
  auto g = s.Goal(box);
  EXPECT_NEAR(g[0], 1.0, 1e-12);
  EXPECT_NEAR(g[1], -0.5, 1e-12);
  const double trunk[3] = {1.0, -0.45, 0.27};
  s.Update(trunk, box, 1.0);
  EXPECT_EQ(s.index(), 1);
  g = s.Goal(box);
  EXPECT_NEAR(g[1], 0.0, 1e-12);  // into the box
  const double box_near[3] = {1.0, 0.75, 0.18};
  s.Update(trunk, box_near, 2.0);  // box within 0.3 m of (1, 1)
  EXPECT_EQ(s.index(), 2);
  g = s.Goal(box_near);
  EXPECT_NEAR(g[0], trunk[0], 1e-12);  // hold where the phase began
  EXPECT_NEAR(g[1], trunk[1], 1e-12);
  EXPECT_EQ(s.completed(), 3);  // the hold phase is reached at once
}

TEST(WalkTaskTest, BoxTermsNeedABoxAndMeasureItsPosition) {
  const std::string dir = std::string(WBMPPI_SOURCE_DIR) + "/models/go1/";
  ModelPtr flat = LoadModel(dir + "flat_planner.xml", "planner");
  WalkTaskConfig c;
  c.costs = {Term(WalkResidual::kBoxPosition, Norm::kL1, 1.0)};
  EXPECT_THROW(WalkTask(flat.get(), c, 40), ConfigError);

  ModelPtr m = LoadModel(dir + "box_push_planner.xml", "planner");
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);  // box at (1, 0), robot at the origin
  mj_forward(m.get(), d.get());
  c.box_target = {2.0, 1.0};
  WalkTask box(m.get(), c, 40);
  box.BeginIteration(m.get(), d.get(), 0.0, 40, 0.01);
  EXPECT_NEAR(box.StageCost(m.get(), d.get(), 1), 1.0 + 1.0, 1e-9);
  // Push line from (1, 0) toward (2, 1): the robot at the origin is 1/sqrt(2) m off it.
  c.costs = {Term(WalkResidual::kPushAlignment, Norm::kL1, 1.0)};
  WalkTask align(m.get(), c, 40);
  align.BeginIteration(m.get(), d.get(), 0.0, 40, 0.01);
  EXPECT_NEAR(align.StageCost(m.get(), d.get(), 1), std::sqrt(0.5), 1e-9);
}

}  // namespace
}  // namespace wbmppi

namespace wbmppi {
namespace {

TEST(WalkTaskTest, TerrainAwareReferenceShortensLegsOverTheBox) {
  // Robot at x = 0.35 before the default climb box (front face at x = 0.6, top at 0.24 m): the
  // front thighs (x = 0.54) see the box 0.3 m ahead, the rear thighs (x = 0.16) see the floor.
  ModelPtr m =
      LoadModel(std::string(WBMPPI_SOURCE_DIR) + "/models/go1/box_climb_planner.xml", "planner");
  SceneConfig scene;
  scene.box.size = {1.0, 0.8, 0.24};
  scene.box.position = {1.1, 0.0};
  ApplyScene(m.get(), scene);
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  d->qpos[0] = 0.35;
  mj_forward(m.get(), d.get());
  WalkTaskConfig c = TerrainTrot({1.1, 0.0, 0.51}, 0.3, 0.3);
  WalkTask task(m.get(), c, 40);
  task.BeginIteration(m.get(), d.get(), 0.0, 40, 0.01);  // warm-up
  {
    testing::AllocationCounter counter;
    task.BeginIteration(m.get(), d.get(), 0.0, 40, 0.01);
    EXPECT_EQ(counter.count(), 0);
  }
  const auto& off = task.depth_offsets();
  EXPECT_NEAR(off[0], -0.12, 1e-6);  // FR: over the box, mean ground 0.12 m
  EXPECT_NEAR(off[1], -0.12, 1e-6);  // FL
  EXPECT_NEAR(off[2], 0.12, 1e-6);   // RR: on the floor
  EXPECT_NEAR(off[3], 0.12, 1e-6);   // RL
  // And the reference follows: front feet 0.12 m higher relative to their hips than rear feet.
  const auto front = task.gait().Foot(0, 0.0, 0.3, off[0]);
  const auto rear = task.gait().Foot(3, 0.0, 0.3, off[3]);
  EXPECT_NEAR(rear[1] - front[1], 0.24, 1e-9);
  // Following the terrain's pitch changes nothing yet: the ground under all four thighs is the
  // floor (only the look-ahead sees the box), so the slope is 0 and the root stays level.
  c.pitch_reference = PitchReference::kTerrain;
  WalkTask terrain(m.get(), c, 40);
  terrain.BeginIteration(m.get(), d.get(), 0.0, 40, 0.01);
  EXPECT_EQ(terrain.terrain_pitch(), 0.0);
  EXPECT_EQ(terrain.attitude_reference()[2], 0.0);
  for (int leg = 0; leg < 4; ++leg) EXPECT_NEAR(terrain.depth_offsets()[leg], off[leg], 1e-12);
}

TEST(WalkTaskTest, LevelFeetPutTheStanceFootUnderTheThighOfAPitchedTrunk) {
  // Root pitched 0.4 rad nose up, trotting in place (speed 0): a stance foot's reference is
  // straight below its thigh joint in the world with level feet, and along the root's z axis
  // without: stance_height * sin(0.4) ahead of it, which on stairs puts the feet
  // ahead of the centre of mass.
  ModelPtr m = Go1();
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  const double pitch = -0.4;  // rotation about y; negative = nose up
  d->qpos[2] = 0.6;
  d->qpos[3] = std::cos(0.5 * pitch);
  d->qpos[5] = std::sin(0.5 * pitch);
  const int thigh = mj_name2id(m.get(), mjOBJ_BODY, "FR_thigh");
  const int foot = mj_name2id(m.get(), mjOBJ_GEOM, "FR_foot");
  for (bool level : {true, false}) {
    WalkTaskConfig c;
    c.gait.level_feet = level;
    GoalPhase g;
    g.gait = GaitKind::kTrot;
    g.speed = 0.0;
    g.position = {0.0, 0.0, 0.6};
    c.goals = {g};
    WalkTask task(m.get(), c, 40);
    task.BeginIteration(m.get(), d.get(), 0.0, 40, 0.01);
    const auto ref = task.Reference(0.1, 0.0);  // FR in stance
    ASSERT_TRUE(task.gait().InStance(0, 0.1));
    for (int i = 0; i < 12; ++i) d->qpos[7 + i] = ref[i];
    mj_forward(m.get(), d.get());
    const double dx = d->geom_xpos[3 * foot] - d->xpos[3 * thigh];
    const double dz = d->xpos[3 * thigh + 2] - d->geom_xpos[3 * foot + 2];
    if (level) {
      EXPECT_NEAR(dx, 0.0, 1e-9);
      EXPECT_NEAR(dz, task.gait().leg(0).stance_height, 1e-9);
    } else {
      EXPECT_NEAR(dx, task.gait().leg(0).stance_height * std::sin(0.4), 1e-9);
    }
  }
}

TEST(WalkTaskTest, TerrainPitchFollowsTheStairsAndLevelsEachLegPair) {
  // Root at x = 1.2 over the default stairs (steps 0.15 m high and 0.2 m deep from x = 0.8):
  // the front thighs (x = 1.388) are over the third step (0.45 m), the rear ones (x = 1.012) over
  // the second (0.30 m). No look-ahead. Pitched with the slope, the front thighs are 0.075 m above
  // and the rear ones 0.075 m below the root centre, so every leg keeps the stance depth.
  ModelPtr m =
      LoadModel(std::string(WBMPPI_SOURCE_DIR) + "/models/go1/stairs_planner.xml", "planner");
  SceneConfig scene;
  scene.stairs = StairsConfig{};
  ApplyScene(m.get(), scene);
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  d->qpos[0] = 1.2;
  d->qpos[2] = 0.9;
  mj_forward(m.get(), d.get());
  WalkTaskConfig c = TerrainTrot({2.1, 0.0, 0.87}, 0.3, 0.0);
  const double slope = std::atan2(0.45 - 0.30, 2 * 0.1881);
  {
    WalkTask task(m.get(), c, 40);  // pitch toward the goal; offsets about the mean of all four
    task.BeginIteration(m.get(), d.get(), 0.0, 40, 0.01);
    EXPECT_NEAR(task.terrain_pitch(), -slope, 1e-9);
    EXPECT_NEAR(task.depth_offsets()[0], -0.075, 1e-9);
    EXPECT_NEAR(task.depth_offsets()[3], 0.075, 1e-9);
  }
  c.pitch_reference = PitchReference::kTerrain;
  c.max_pitch = 0.7;
  WalkTask task(m.get(), c, 40);
  task.BeginIteration(m.get(), d.get(), 0.0, 40, 0.01);
  for (int leg = 0; leg < 4; ++leg) EXPECT_NEAR(task.depth_offsets()[leg], 0.0, 1e-9);
  // The attitude reference is a pure pitch of minus the slope (nose up) about y.
  const auto& q = task.attitude_reference();
  EXPECT_NEAR(q[0], std::cos(-0.5 * slope), 1e-9);
  EXPECT_NEAR(q[2], std::sin(-0.5 * slope), 1e-9);
  // The clamp still applies.
  c.max_pitch = 0.1;
  WalkTask clamped(m.get(), c, 40);
  clamped.BeginIteration(m.get(), d.get(), 0.0, 40, 0.01);
  EXPECT_NEAR(clamped.attitude_reference()[2], std::sin(-0.05), 1e-9);
}

// The term sets partition the residuals: each residual is evaluated, at its full size, by the set
// TermSetOf names and by no other, so the composed WalkTask can never drop or double a term.
TEST(TermSetTest, EachResidualIsEvaluatedByExactlyItsOwnTermSet) {
  const std::string dir = std::string(WBMPPI_SOURCE_DIR) + "/models/go1/";
  ModelPtr m = LoadModel(dir + "box_push_planner.xml", "planner");
  const RobotDescription robot = RobotDescription::FromModel(m.get(), RobotConfig{}, "test");
  BodyTerms body(robot.root_qpos, robot.root_dof, 0.1, 0.5, robot.root_body, robot.foot_geoms());
  LegTerms legs(m.get(), robot, GaitConfig{}, "home", 10);
  BoxTerms box(m.get(), "box", {2.0, 0.0});
  DataPtr d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());
  body.Prepare(d->qpos, {1, 0, 0.27}, 0.3, nullptr, nullptr);
  legs.Prepare(false, 0.0, 10, 0.01, 0.0, nullptr, 0.0);
  box.Prepare(1.0, 0.0);
  for (const auto& [name, kind] : WalkResidualNames()) {
    double r[kMaxJoints];
    const double target[3] = {0, 0, 0};
    const int sizes[4] = {body.Residual(kind, d.get(), r), legs.Residual(kind, d.get(), 3, r),
                          box.Residual(kind, d.get(), d->qpos + robot.root_qpos, r),
                          SiteResidual(kind, 0, target, d.get(), r)};
    for (int set = 0; set < 4; ++set)
      EXPECT_EQ(sizes[set], set == static_cast<int>(TermSetOf(kind))
                                ? ResidualSize(kind, robot.joints(), robot.feet())
                                : 0)
          << name << " in term set " << set;
  }
  EXPECT_THROW(BoxTerms(m.get(), "FR_thigh", {0.0, 0.0}), ConfigError);  // a hinged body
}

// The generic residuals: upright is 0 standing, 1 on the side, 2 upside down (a rotation of the
// root's quaternion); posture is 0 at the keyframe pose and the joint offset elsewhere.
TEST(GenericResidualTest, UprightAndPostureAgainstKnownPoses) {
  const std::string dir = std::string(WBMPPI_SOURCE_DIR) + "/models/go1/";
  ModelPtr m = LoadModel(dir + "flat_planner.xml", "planner");
  const RobotDescription robot = RobotDescription::FromModel(m.get(), RobotConfig{}, "test");
  BodyTerms body(robot.root_qpos, robot.root_dof, 0.1, 0.5, robot.root_body, robot.foot_geoms());
  LegTerms legs(m.get(), robot, GaitConfig{}, "home", 10);
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  double r[kMaxJoints];
  ASSERT_EQ(body.Residual(WalkResidual::kUpright, d.get(), r), 1);
  EXPECT_NEAR(r[0], 0.0, 1e-12);
  double* q = d->qpos + robot.root_qpos + 3;
  const double h = std::sqrt(0.5);
  q[0] = h, q[1] = h, q[2] = 0, q[3] = 0;  // 90 degrees about x: on its side
  body.Residual(WalkResidual::kUpright, d.get(), r);
  EXPECT_NEAR(r[0], 1.0, 1e-12);
  q[0] = 0, q[1] = 0, q[2] = 1, q[3] = 0;  // 180 degrees about y: upside down
  body.Residual(WalkResidual::kUpright, d.get(), r);
  EXPECT_NEAR(r[0], 2.0, 1e-12);
  ASSERT_EQ(legs.Residual(WalkResidual::kPosture, d.get(), 0, r), 12);
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(r[i], 0.0, 1e-12) << i;
  d->qpos[robot.joint_qpos[4]] += 0.3;  // the second leg's thigh
  legs.Residual(WalkResidual::kPosture, d.get(), 0, r);
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(r[i], i == 4 ? 0.3 : 0.0, 1e-12) << i;
}

// com_over_feet against its definition: the mass-weighted mean of the robot's body centres
// (MuJoCo's xipos) minus the mean of the foot geoms' positions, horizontally; unchanged when the
// whole robot moves, changed by a leg's swing.
TEST(GenericResidualTest, ComOverFeetAgainstTheMassWeightedBodyCentres) {
  const std::string dir = std::string(WBMPPI_SOURCE_DIR) + "/models/go1/";
  ModelPtr m = LoadModel(dir + "flat_planner.xml", "planner");
  const RobotDescription robot = RobotDescription::FromModel(m.get(), RobotConfig{}, "test");
  BodyTerms body(robot.root_qpos, robot.root_dof, 0.1, 0.5, robot.root_body, robot.foot_geoms());
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  d->qpos[robot.joint_qpos[1]] += 0.4;  // the first leg's thigh swings forward
  mj_forward(m.get(), d.get());
  double com[2] = {0, 0}, mass = 0, feet[2] = {0, 0};
  for (int b = 1; b < m->nbody; ++b) {
    mass += m->body_mass[b];
    for (int i = 0; i < 2; ++i) com[i] += m->body_mass[b] * d->xipos[3 * b + i];
  }
  for (const LegDescription& leg : robot.legs)
    for (int i = 0; i < 2; ++i) feet[i] += d->geom_xpos[3 * leg.foot_geom + i] / robot.feet();
  double r[2];
  ASSERT_EQ(body.Residual(WalkResidual::kComOverFeet, d.get(), r), 2);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(r[i], com[i] / mass - feet[i], 1e-12) << i;
  EXPECT_GT(std::abs(r[0]), 1e-3);  // the swung leg moved the centre of mass off the feet' centre
  const double before[2] = {r[0], r[1]};
  d->qpos[robot.root_qpos] += 0.7;  // the whole robot 0.7 m along x, 0.2 m along y
  d->qpos[robot.root_qpos + 1] += 0.2;
  mj_forward(m.get(), d.get());
  body.Residual(WalkResidual::kComOverFeet, d.get(), r);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(r[i], before[i], 1e-12) << i;
}

// Site residuals measure the named site against the term's target (the Go1's imu site sits at the
// root's origin), in the task's cost; a missing site or a wrong target size is rejected by name.
TEST(GenericResidualTest, SiteHeightAndPositionOfANamedSite) {
  const std::string dir = std::string(WBMPPI_SOURCE_DIR) + "/models/go1/";
  ModelPtr m = LoadModel(dir + "flat_planner.xml", "planner");
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  d->qpos[0] = 0.3;
  mj_forward(m.get(), d.get());
  const int imu = mj_name2id(m.get(), mjOBJ_SITE, "imu");
  ASSERT_GE(imu, 0);
  double r[3];
  const double height[1] = {0.2}, at[3] = {1.0, -0.5, 0.0};
  ASSERT_EQ(SiteResidual(WalkResidual::kSiteHeight, imu, height, d.get(), r), 1);
  EXPECT_NEAR(r[0], d->qpos[2] - 0.2, 1e-12);  // the root's height, 0.27 m at the keyframe
  ASSERT_EQ(SiteResidual(WalkResidual::kSitePosition, imu, at, d.get(), r), 3);
  EXPECT_NEAR(r[0], 0.3 - 1.0, 1e-12);
  EXPECT_NEAR(r[1], 0.0 + 0.5, 1e-12);
  EXPECT_NEAR(r[2], d->qpos[2], 1e-12);
  // In a task: the stage cost grows by weight x (height - target)^2 for a site_height term.
  WalkTaskConfig config;
  WalkTask plain(m.get(), config, 10, RobotConfig{}, "home");
  WalkCostTerm term;
  term.residual = WalkResidual::kSiteHeight;
  term.weight = 7.0;
  term.site = "imu";
  term.target = {0.2};
  config.costs.push_back(term);
  WalkTask with_site(m.get(), config, 10, RobotConfig{}, "home");
  plain.BeginIteration(m.get(), d.get(), 0.0, 10, 0.01);
  with_site.BeginIteration(m.get(), d.get(), 0.0, 10, 0.01);
  const double dz = d->site_xpos[3 * imu + 2] - 0.2;
  EXPECT_NEAR(with_site.StageCost(m.get(), d.get(), 0) - plain.StageCost(m.get(), d.get(), 0),
              7.0 * dz * dz, 1e-9);
  config.costs.back().site = "nose";
  try {
    WalkTask bad(m.get(), config, 10, RobotConfig{}, "home");
    ADD_FAILURE() << "a missing site was accepted";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("task.costs[" + std::to_string(config.costs.size() - 1) + "].site"),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find("no site 'nose' (sites: imu)"), std::string::npos) << msg;
  }
  // A per-joint scale must have one entry per actuated joint of the robot (known with the model).
  WalkTaskConfig scaled;
  scaled.costs = {WalkCostTerm{}};
  scaled.costs[0].residual = WalkResidual::kEffort;
  scaled.costs[0].scale = {1, 2};
  try {
    WalkTask bad(m.get(), scaled, 10, RobotConfig{}, "home");
    ADD_FAILURE() << "a 2-entry joint scale was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("task.costs[0].scale': has 2 entries; allowed 0 or 12"),
              std::string::npos)
        << e.what();
  }
  // The config rejects a site term without its target, and a site on a non-site residual.
  EXPECT_THROW(LoadRunConfig(std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml",
                             {"task.costs=[{residual: site_height, site: imu}]"}),
               ConfigError);
  EXPECT_THROW(LoadRunConfig(std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml",
                             {"task.costs=[{residual: upright, site: imu}]"}),
               ConfigError);
  EXPECT_NO_THROW(
      LoadRunConfig(std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml",
                    {"task.costs=[{residual: site_height, site: imu, target: [0.27]}]"}));
}

// A stand phase whose goal lies 0.5 m to the left: by default (the paper code's rule) the
// orientation reference turns to face it (yaw pi/2); with stand_holds_yaw it keeps the yaw it had
// (0 here, the keyframe's heading).
TEST(WalkTaskTest, StandHoldsYawKeepsTheHeadingOfAStandingRobot) {
  ModelPtr m = Go1();
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  mj_forward(m.get(), d.get());
  WalkTaskConfig c;
  GoalPhase g;
  g.position = {0.0, 0.5, 0.27};
  g.gait = GaitKind::kStand;
  c.goals = {g};
  for (bool hold : {false, true}) {
    c.stand_holds_yaw = hold;
    WalkTask task(m.get(), c, 10);
    task.BeginIteration(m.get(), d.get(), 0.0, 10, 0.01);
    const auto& q = task.attitude_reference();
    const double yaw =
        std::atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3]));
    EXPECT_NEAR(yaw, hold ? 0.0 : M_PI / 2, 1e-9) << hold;
  }
}

// foot_clearance follows the trot's swing: 0 for every foot in a stand phase and for stance feet.
// For a swinging foot, its height above its keyframe height minus the gait's lift at that step
// (at the keyframe pose: minus the lift). joint_acceleration reads MuJoCo's qacc.
TEST(GenericResidualTest, FootClearanceFollowsTheSwingAndJointAccelerationIsQacc) {
  ModelPtr m = Go1();
  const RobotDescription robot = RobotDescription::FromModel(m.get(), RobotConfig{}, "test");
  LegTerms legs(m.get(), robot, GaitConfig{}, "home", 40);
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  mj_forward(m.get(), d.get());
  double r[kMaxJoints];
  legs.Prepare(false, 0.0, 40, 0.01, 0.0, nullptr, 0.0);
  ASSERT_EQ(legs.Residual(WalkResidual::kFootClearance, d.get(), 10, r), 4);
  for (int f = 0; f < 4; ++f) EXPECT_EQ(r[f], 0.0) << f;
  legs.Prepare(true, 0.0, 40, 0.01, 0.3, nullptr, 0.0);
  const TrotGait& gait = legs.gait();
  int swinging = 0;
  for (int k = 0; k <= 40; ++k) {
    legs.Residual(WalkResidual::kFootClearance, d.get(), k, r);
    for (int f = 0; f < 4; ++f) {
      const double t = 0.01 * k;
      if (gait.InStance(f, t)) {
        EXPECT_EQ(r[f], 0.0) << k << " " << f;
      } else {
        ++swinging;
        EXPECT_NEAR(r[f], -gait.SwingLift(f, t), 1e-12) << k << " " << f;
      }
    }
  }
  EXPECT_GT(swinging, 20);  // 0.4 s of a 0.5 s trot at duty 0.7: every foot swings in it
  d->qpos[robot.root_qpos + 2] += 0.05;  // the root 5 cm up: the feet too
  mj_forward(m.get(), d.get());
  legs.Residual(WalkResidual::kFootClearance, d.get(), 30, r);
  for (int f = 0; f < 4; ++f) {
    if (!gait.InStance(f, 0.3)) {
      EXPECT_NEAR(r[f], 0.05 - gait.SwingLift(f, 0.3), 1e-9) << f;
    }
  }
  ASSERT_EQ(legs.Residual(WalkResidual::kJointAcceleration, d.get(), 0, r), 12);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(r[i], d->qacc[robot.joint_dof[i]]) << i;
}

// The Go1 at its keyframe with its body terms, which read the model's masses and gravity.
struct Go1Body {
  ModelPtr m = Go1();
  RobotDescription robot = RobotDescription::FromModel(m.get(), RobotConfig{}, "test");
  BodyTerms body{robot.root_qpos, robot.root_dof,     0.1,    0.5,
                 robot.root_body, robot.foot_geoms(), m.get()};
  DataPtr d{mj_makeData(m.get())};
  Go1Body() { mj_resetDataKeyframe(m.get(), d.get(), 0); }
  // Every joint and the root moving (and spinning), then MuJoCo's position and velocity passes.
  void Move() {
    for (int i = 0; i < m->nv; ++i) d->qvel[i] = 0.3 * std::sin(1.7 * i + 0.4);
    mj_forward(m.get(), d.get());
  }
};

// com_velocity against MuJoCo's own subtree velocity (mj_subtreeVel's subtree_linvel of the
// root) for a moving, spinning robot with every joint moving; 0 without the model's masses.
TEST(GenericResidualTest, ComVelocityIsTheSubtreeLinearVelocity) {
  Go1Body g;
  const ModelPtr& m = g.m;
  const RobotDescription& robot = g.robot;
  const BodyTerms& body = g.body;
  const DataPtr& d = g.d;
  g.Move();
  double r[3];
  ASSERT_EQ(body.Residual(WalkResidual::kComVelocity, d.get(), r), 3);
  mj_subtreeVel(m.get(), d.get());
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(r[k], d->subtree_linvel[3 * robot.root_body + k], 1e-12) << k;
  EXPECT_GT(std::abs(r[0]) + std::abs(r[1]) + std::abs(r[2]), 0.05);  // not trivially 0
  BodyTerms massless(robot.root_qpos, robot.root_dof, 0.1, 0.5, robot.root_body, {});
  massless.Residual(WalkResidual::kComVelocity, d.get(), r);
  EXPECT_EQ(r[0], 0.0);
}

// capture_point against its definition: com + v_com sqrt(h / |g|) - the feet's centroid, h the
// centre of mass's height above the feet's mean height, v_com from mj_subtreeVel; standing still
// it is com_over_feet; a commanded speed moves the reference along the heading by speed * tau.
TEST(GenericResidualTest, CapturePointIsTheInvertedPendulumsStoppingPoint) {
  Go1Body g;
  const RobotDescription& robot = g.robot;
  BodyTerms& body = g.body;
  const DataPtr& d = g.d;
  mj_forward(g.m.get(), d.get());
  double still[2], cof[2];
  body.Prepare(d->qpos, {5, 0, 0.27}, 0.0, nullptr, nullptr);
  ASSERT_EQ(body.Residual(WalkResidual::kCapturePoint, d.get(), still), 2);
  body.Residual(WalkResidual::kComOverFeet, d.get(), cof);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(still[i], cof[i], 1e-12) << i;

  g.Move();
  mj_subtreeVel(g.m.get(), d.get());
  const double* com = d->subtree_com + 3 * robot.root_body;
  const double* v = d->subtree_linvel + 3 * robot.root_body;
  double feet[3] = {0, 0, 0};
  for (const LegDescription& leg : robot.legs)
    for (int i = 0; i < 3; ++i) feet[i] += d->geom_xpos[3 * leg.foot_geom + i] / robot.feet();
  const double tau = std::sqrt((com[2] - feet[2]) / 9.81);
  ASSERT_GT(tau, 0.1);  // the Go1 standing: about 0.25 m up, tau about 0.16 s
  const double speed = 0.4;
  body.Prepare(d->qpos, {5, 0, 0.27}, speed, nullptr, nullptr);  // heading +x, to the goal
  double r[2];
  body.Residual(WalkResidual::kCapturePoint, d.get(), r);
  EXPECT_NEAR(r[0], com[0] + v[0] * tau - feet[0] - speed * tau, 1e-9);
  EXPECT_NEAR(r[1], com[1] + v[1] * tau - feet[1], 1e-9);
  EXPECT_GT(std::abs(v[0]) * tau, 0.01);  // the velocity's share is not trivially 0
}

// Gait fields left to the model are read from it, per leg: the Go1's 0.213 m links (its MJCF
// offsets), the keyframe's standing angles, knees bending backwards (negative keyframe knee
// angles), +y hinge axes, the diagonal-pair phase offsets, and each leg's stance depth as the
// forward kinematics of its pose. Set fields are kept; a missing keyframe is a config error.
TEST(ResolveGaitTest, LegLengthsHomeAndStanceComeFromTheModelUnlessSet) {
  ModelPtr m = Go1();
  const RobotDescription robot = RobotDescription::FromModel(m.get(), RobotConfig{}, "test");
  const GaitModel g = ResolveGait(GaitConfig{}, m.get(), robot, "home");
  ASSERT_EQ(g.legs.size(), 4u) << g.no_trot;
  ASSERT_EQ(g.home.size(), 12u);
  const double offsets[4] = {0.0, 0.5, 0.5, 0.0};
  for (int leg = 0; leg < 4; ++leg) {
    const TrotLeg& l = g.legs[leg];
    EXPECT_EQ(l.thigh_length, 0.213);
    EXPECT_EQ(l.calf_length, 0.213);
    EXPECT_EQ(l.knee, -1.0);
    EXPECT_EQ(l.axis_sign[0], 1.0);
    EXPECT_EQ(l.axis_sign[1], 1.0);
    EXPECT_EQ(l.phase_offset, offsets[leg]);
    for (int j = 0; j < 3; ++j) EXPECT_EQ(l.actuator[j], 3 * leg + j);
    EXPECT_EQ(g.home[3 * leg], 0.0);
    EXPECT_EQ(g.home[3 * leg + 1], 0.9);
    EXPECT_EQ(g.home[3 * leg + 2], -1.8);
    EXPECT_DOUBLE_EQ(l.stance_height, 0.213 * (std::cos(0.9) + std::cos(0.9 - 1.8)));
  }
  GaitConfig set;
  set.thigh_length = 0.3;
  set.calf_length = 0.25;
  set.stance_height = 0.4;
  set.home = {0.1, 0.7, -1.4};
  const GaitModel kept = ResolveGait(set, m.get(), robot, "no_such_key");  // nothing to read
  ASSERT_EQ(kept.legs.size(), 4u);
  for (const TrotLeg& l : kept.legs) {
    EXPECT_EQ(l.thigh_length, 0.3);
    EXPECT_EQ(l.calf_length, 0.25);
    EXPECT_EQ(l.stance_height, 0.4);
    EXPECT_EQ(kept.home[l.actuator[0]], 0.1);
    EXPECT_EQ(kept.home[l.actuator[1]], 0.7);
    EXPECT_EQ(kept.home[l.actuator[2]], -1.4);
  }
  try {
    ResolveGait(GaitConfig{}, m.get(), robot, "no_such_key");
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("task.gait.home"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wbmppi

namespace wbmppi {
namespace {

TEST(TaskRegistryTest, AKindRegisteredInItsOwnFileIsBuiltByTheLoopFromTheConfig) {
  // A kind registered here, as a task's own source file would: the planning stack builds it
  // when task.kind names it, with the config's task and robot sections and keyframe.
  static int built = 0;
  static std::string keyframe;
  const bool first = RegisterTaskKind("registry_test", [](const TaskSetup& s) {
    ++built;
    keyframe = s.keyframe;
    return std::make_unique<WalkTask>(s.model, *s.config, s.max_horizon, *s.robot, s.keyframe);
  });
  EXPECT_TRUE(first);
  EXPECT_FALSE(RegisterTaskKind("registry_test", nullptr)) << "a second registration is refused";
  EXPECT_TRUE(IsTaskKind("walk"));
  EXPECT_NE(TaskKindNames().find("registry_test"), std::string::npos);
  const RunConfig c = LoadRunConfig(std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml",
                                    {"task.kind=registry_test"});
  const PlanningStack stack = BuildPlanningStack(c, c.planner.horizon);
  EXPECT_EQ(built, 1);
  EXPECT_EQ(keyframe, "home");
  EXPECT_EQ(stack.task->cost_term_names().size(), c.task.costs.size());
  try {
    MakeTask("no_such_kind", TaskSetup{});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("registered: manipulation, registry_test, walk"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace wbmppi

namespace wbmppi {
namespace {

TEST(GoalSequenceTest, ALateralOffsetAndRealignWalkBackBehindALostBox) {
  // Approach 0.5 m behind the box and 0.13 m left of the push line, then push from that line with
  // realign_distance 0.2: the sequence goes back to the approach while the root is less than
  // 0.2 m behind the box or more than 0.2 m off its line.
  GoalPhase approach, push;
  approach.target = push.target = GoalTarget::kBox;
  approach.box_offset = 0.5;
  push.box_offset = -0.2;
  approach.box_lateral = push.box_lateral = 0.13;
  approach.threshold = 0.05;
  push.done_when = DoneWhen::kBox;
  push.threshold = 0.1;
  push.realign_distance = 0.2;
  GoalSequence s({approach, push}, {2.5, 0.0});
  double box[3] = {1.0, 0.0, 0.1};
  auto goal = s.Goal(box);
  EXPECT_NEAR(goal[0], 0.5, 1e-12);
  EXPECT_NEAR(goal[1], 0.13, 1e-12);
  const double behind[3] = {0.5, 0.13, 0.27};
  s.Update(behind, box, 0.0);
  EXPECT_EQ(s.index(), 1);
  goal = s.Goal(box);
  EXPECT_NEAR(goal[0], 1.2, 1e-12);
  EXPECT_NEAR(goal[1], 0.13, 1e-12);
  const double pushing[3] = {0.7, 0.13, 0.27};  // 0.3 m behind, on its line
  s.Update(pushing, box, 0.1);
  EXPECT_EQ(s.index(), 1);
  const double past[3] = {0.9, 0.13, 0.27};  // only 0.1 m behind
  s.Update(past, box, 0.2);
  EXPECT_EQ(s.index(), 0);
  s.Update(behind, box, 0.3);
  EXPECT_EQ(s.index(), 1);
  // The box rolled to (1, 0.5): the push line turns; the root is 0.51 m right of the new line.
  box[1] = 0.5;
  s.Update(behind, box, 0.4);
  EXPECT_EQ(s.index(), 0);
  // Without realign_distance the push phase keeps its goal however the root stands.
  GoalPhase keep = push;
  keep.realign_distance = 0;
  GoalSequence k({approach, keep}, {2.5, 0.0});
  box[1] = 0;
  k.Update(behind, box, 0.0);
  k.Update(past, box, 0.1);
  EXPECT_EQ(k.index(), 1);
  EXPECT_THROW(GoalSequence({push, approach}, {2.5, 0.0}), ConfigError);  // nothing to go back to
}

TEST(GoalSequenceTest, SettleHoldStopsAtTheRootWhileTheObjectSettles) {
  // A push phase 0.2 m beyond the object, done once it has stayed within 0.15 m of its target
  // (2, 0) for 0.5 s, with settle_hold: while it is within and settling, the goal is where the
  // root stood when it came within.
  GoalPhase push, after;
  push.target = GoalTarget::kBox;
  push.box_offset = -0.2;
  push.done_when = DoneWhen::kBox;
  push.threshold = 0.15;
  push.settle_s = 0.5;
  push.settle_hold = true;
  after.target = GoalTarget::kHold;
  GoalSequence s({push, after}, {2.0, 0.0});
  double box[3] = {1.0, 0.0, 0.1};
  const double start[3] = {0.5, 0.0, 0.27};
  s.Update(start, box, 0.0);
  EXPECT_FALSE(s.holding_to_settle());
  EXPECT_NEAR(s.Goal(box)[0], 1.2, 1e-12);
  box[0] = 1.9;  // within 0.1 m of its target
  const double near[3] = {1.5, 0.1, 0.27};
  s.Update(near, box, 1.0);
  EXPECT_TRUE(s.holding_to_settle());
  EXPECT_NEAR(s.Goal(box)[0], 1.5, 1e-12);
  EXPECT_NEAR(s.Goal(box)[1], 0.1, 1e-12);
  const double moved[3] = {1.6, 0.0, 0.27};  // the root moves; the goal stays
  s.Update(moved, box, 1.3);
  EXPECT_NEAR(s.Goal(box)[0], 1.5, 1e-12);
  box[0] = 2.3;  // rolled through: 0.3 m past, out of the threshold; the push resumes from beyond
  s.Update(moved, box, 1.4);
  EXPECT_FALSE(s.holding_to_settle());
  EXPECT_NEAR(s.Goal(box)[0], 2.1, 1e-12);  // 0.2 m beyond it along the way back, -x
  box[0] = 2.05;
  const double back[3] = {1.8, 0.0, 0.27};
  s.Update(back, box, 1.5);
  EXPECT_TRUE(s.holding_to_settle());
  EXPECT_NEAR(s.Goal(box)[0], 1.8, 1e-12);
  s.Update(back, box, 2.0);  // 0.5 s within: reached; the next phase holds
  EXPECT_EQ(s.index(), 1);
  EXPECT_FALSE(s.holding_to_settle());
  // Without settle_hold the goal runs on beyond the object while it settles.
  push.settle_hold = false;
  GoalSequence k({push, after}, {2.0, 0.0});
  box[0] = 1.9;
  k.Update(near, box, 0.0);
  EXPECT_FALSE(k.holding_to_settle());
  EXPECT_NEAR(k.Goal(box)[0], 2.1, 1e-12);
}

TEST(GoalSequenceTest, SettleNeedsAnUnbrokenStretchWithinTheThreshold) {
  // settle_s 0.5: a box that passes through its target (within 0.1 m at t = 0.0 .. 0.3, out at
  // 0.4) has not reached it; within again from 0.5, the phase is reached at 1.0.
  GoalPhase push, hold;
  push.done_when = DoneWhen::kBox;
  push.threshold = 0.1;
  push.settle_s = 0.5;
  GoalSequence s({push, hold}, {2.0, 0.0});
  const double root[3] = {0, 0, 0.27};
  for (int k = 0; k <= 10; ++k) {
    const double box[3] = {k == 4 ? 2.3 : 2.05, 0.0, 0.1};
    s.Update(root, box, 0.1 * k);
    EXPECT_EQ(s.index(), k < 10 ? 0 : 1) << "t = " << 0.1 * k;
  }
}

TEST(GoalSequenceTest, AHeadingPhaseIsReachedOnlyWithinItsHeadingThreshold) {
  // Turn to 90 degrees within 10, at the spot (1, 2) within the default 0.2 m. The yaws are given
  // in any turn: -259.9 degrees is 100.1, -260.1 is 99.9.
  GoalPhase turn, after;
  turn.position = {1.0, 2.0, 1.0};
  turn.face = Facing::kHeading;
  turn.heading = 90;
  turn.heading_threshold = 10;
  GoalSequence s({turn, after});
  auto at_yaw = [](double deg, double x) {
    const double h = 0.5 * deg * M_PI / 180;
    return std::array<double, 7>{x, 2.0, 1.0, std::cos(h), 0.0, 0.0, std::sin(h)};
  };
  s.Update(at_yaw(0, 1.0).data(), nullptr, 0.0);
  EXPECT_EQ(s.completed(), 0);
  s.Update(at_yaw(79.9, 1.0).data(), nullptr, 0.1);
  EXPECT_EQ(s.completed(), 0);
  s.Update(at_yaw(80.1, 1.5).data(), nullptr, 0.2);  // the heading, but 0.5 m from the spot
  EXPECT_EQ(s.completed(), 0);
  s.Update(at_yaw(-259.9, 1.0).data(), nullptr, 0.3);  // 100.1 degrees: outside, past the heading
  EXPECT_EQ(s.completed(), 0);
  s.Update(at_yaw(-260.1, 1.1).data(), nullptr, 0.4);  // 99.9 degrees, 0.1 m off: reached
  EXPECT_EQ(s.completed(), 1);
  EXPECT_EQ(s.index(), 1);
}

TEST(BoxTermsTest, VelocityResidualIsTheBoxVelocityLessTheCommandedSpeedTowardItsTarget) {
  ModelPtr m =
      LoadModel(std::string(WBMPPI_SOURCE_DIR) + "/models/go1/box_push_planner.xml", "planner");
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);  // the box at (1, 0)
  const int dof = m->jnt_dofadr[m->body_jntadr[mj_name2id(m.get(), mjOBJ_BODY, "box")]];
  d->qvel[dof] = 0.5;
  d->qvel[dof + 1] = 0.1;
  BoxTerms box(m.get(), "box", {1.0, 2.0});  // straight ahead of it in +y
  box.Prepare(2.0, 0.3);                     // phase box_weight 2, commanded 0.3 m/s
  double r[2];
  ASSERT_EQ(box.Residual(WalkResidual::kBoxVelocity, d.get(), d->qpos, r), 2);
  EXPECT_NEAR(r[0], 2.0 * 0.5, 1e-12);
  EXPECT_NEAR(r[1], 2.0 * (0.1 - 0.3), 1e-12);
}

TEST(BoxTermsTest, RestPositionIsWhereTheBallStopsWhenLetGo) {
  // Hand case: at (1, 0) moving (0.6, 0.8) m/s (1 m/s) with a = 2 m/s^2, it stops 0.25 m on.
  ModelPtr m = LoadModel(std::string(WBMPPI_SOURCE_DIR) + "/models/go1/ball_plant.xml", "plant");
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  const int ball = mj_name2id(m.get(), mjOBJ_BODY, "ball");
  const int q = m->jnt_qposadr[m->body_jntadr[ball]], v = m->jnt_dofadr[m->body_jntadr[ball]];
  d->qpos[q] = 1.0;
  d->qpos[q + 1] = 0.0;
  d->qvel[v] = 0.6;
  d->qvel[v + 1] = 0.8;
  BoxTerms hand(m.get(), "ball", {2.0, 1.0}, 2.0);
  hand.Prepare(0.5, 0.0);  // phase box_weight 0.5
  double r[2];
  ASSERT_EQ(hand.Residual(WalkResidual::kBoxRestPosition, d.get(), d->qpos, r), 2);
  EXPECT_NEAR(r[0], 0.5 * (1.0 + 0.25 * 0.6 - 2.0), 1e-12);
  EXPECT_NEAR(r[1], 0.5 * (0.0 + 0.25 * 0.8 - 1.0), 1e-12);

  // Physics: the 0.1 m ball (rolling friction 0.02 m) rolled away from the robot at 1.2 m/s
  // without slip decelerates at 5/7 mu_r g / r = 1.40 m/s^2 (a solid sphere), so it stops
  // v^2 / (2 a) = 0.51 m on. The term's prediction at release is where the plant's ball stops.
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  const double r_ball = m->geom_size[3 * m->body_geomadr[ball]];
  const double mu_r = m->geom_friction[3 * m->body_geomadr[ball] + 2];
  const double a = 5.0 / 7.0 * mu_r * 9.81 / r_ball;
  d->qvel[v] = 1.2;
  d->qvel[v + 4] = 1.2 / r_ball;                  // angular velocity about y: rolling along +x
  BoxTerms rest(m.get(), "ball", {0.0, 0.0}, a);  // target at the origin: r = predicted rest
  rest.Prepare(1.0, 0.0);
  ASSERT_EQ(rest.Residual(WalkResidual::kBoxRestPosition, d.get(), d->qpos, r), 2);
  const double predicted = r[0];
  EXPECT_NEAR(predicted - d->qpos[q], 1.2 * 1.2 / (2 * a), 1e-12);
  for (int k = 0; k < 3000 && (k < 10 || std::abs(d->qvel[v]) > 1e-4); ++k)
    mj_step(m.get(), d.get());
  EXPECT_LT(std::abs(d->qvel[v]), 1e-3) << "the ball has not stopped";
  EXPECT_NEAR(d->qpos[q], predicted, 0.03) << "rolled " << d->qpos[q] - 0.6 << " m";
  EXPECT_NEAR(d->qpos[q + 1], 0.0, 1e-3);
}

TEST(BoxTermsTest, RestPositionNeedsTheObjectsDeceleration) {
  ModelPtr m =
      LoadModel(std::string(WBMPPI_SOURCE_DIR) + "/models/go1/ball_planner.xml", "planner");
  WalkTaskConfig c;
  c.box_body = "ball";
  c.costs = {WalkCostTerm{}};
  c.costs[0].residual = WalkResidual::kBoxRestPosition;
  try {
    WalkTask bad(m.get(), c, 10, RobotConfig{}, "home");
    ADD_FAILURE() << "box_rest_position without a deceleration was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("task.costs[0].residual': 'box_rest_position' needs the "
                                         "object's deceleration: field 'task.object_deceleration' "
                                         "is 0; allowed (0, 1000] m/s^2"),
              std::string::npos)
        << e.what();
  }
  c.object_deceleration = 1.4;
  EXPECT_NO_THROW(WalkTask(m.get(), c, 10, RobotConfig{}, "home"));
  EXPECT_THROW(LoadRunConfig(std::string(WBMPPI_SOURCE_DIR) + "/configs/ball_dribble.yaml",
                             {"task.object_deceleration=-1"}),
               ConfigError);
}

TEST(GenericResidualTest, BodyPositionIsTheBodysOriginLessItsTarget) {
  ModelPtr m =
      LoadModel(std::string(WBMPPI_SOURCE_DIR) + "/models/go1/flat_planner.xml", "planner");
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  mj_forward(m.get(), d.get());
  const int foot = mj_name2id(m.get(), mjOBJ_BODY, "FR_calf");
  const double target[3] = {0.1, -0.2, 0.3};
  double r[3];
  ASSERT_EQ(SiteResidual(WalkResidual::kBodyPosition, foot, target, d.get(), r), 3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r[i], d->xpos[3 * foot + i] - target[i], 1e-12);
}

}  // namespace
}  // namespace wbmppi
