// A fixed-base robot (models/arm6/arm6.xml) and the manipulation task kind: the robot description
// without a free root, the kind's own config section, its residuals against hand-computed values,
// and the errors for what a fixed base or the model lacks.
#include "wbmppi/task/manipulation_task.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "alloc_counter.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/config/run_config.h"
#include "wbmppi/loop/planning_stack.h"
#include "wbmppi/loop/sync_runner.h"
#include "wbmppi/robot/mujoco_handles.h"
#include "wbmppi/robot/robot_description.h"

namespace wbmppi {
namespace {

const std::string kArmModel = std::string(WBMPPI_SOURCE_DIR) + "/models/arm6/arm6.xml";
const std::string kArmPush = std::string(WBMPPI_SOURCE_DIR) + "/configs/arm_push.yaml";

ModelPtr LoadArm() {
  char error[1000] = "";
  ModelPtr m(mj_loadXML(kArmModel.c_str(), nullptr, error, sizeof(error)));
  EXPECT_TRUE(m) << error;
  return m;
}

// Expects `f` to throw a ConfigError whose message contains every fragment.
template <class F>
void ExpectError(F f, const std::vector<std::string>& fragments) {
  try {
    f();
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    for (const std::string& s : fragments)
      EXPECT_NE(msg.find(s), std::string::npos) << msg << "\nlacks: " << s;
  }
}

void BuildArm(const std::vector<std::string>& sets) {
  const RunConfig c = LoadRunConfig(kArmPush, sets);
  BuildPlanningStack(c, c.planner.horizon);
}

TEST(FixedBaseTest, AnArmWeldedToTheWorldIsARobotWithoutAFreeRoot) {
  ModelPtr m = LoadArm();
  // The block is the model's only free body, but it carries no actuated joint: not the root.
  const RobotDescription r = RobotDescription::FromModel(m.get(), RobotConfig{}, "test", "block");
  EXPECT_FALSE(r.floating());
  EXPECT_EQ(r.root_name, "base");
  EXPECT_EQ(r.root_qpos, -1);
  EXPECT_EQ(r.root_dof, -1);
  EXPECT_EQ(r.joints(), 6);
  EXPECT_EQ(r.feet(), 0) << "a fixed base has no feet unless robot.feet names them";
  EXPECT_EQ(r.object_coords, 3);
  EXPECT_EQ(r.object_qpos, 6);  // after the six hinges
  ExpectError([&] { r.RequireFloating("who", "this term"); },
              {"who: this term needs a floating base", "'base' is welded to the world"});
  RobotConfig named;
  named.root_body = "base";
  EXPECT_FALSE(RobotDescription::FromModel(m.get(), named, "test").floating());
  named.root_body = "upper_arm_link";  // hinged: neither free nor welded
  ExpectError([&] { RobotDescription::FromModel(m.get(), named, "test"); },
              {"robot.root_body", "upper_arm_link", "free bodies: block", "welded: base"});
}

TEST(FixedBaseTest, FloatingBaseConsumersSaySoForAnArm) {
  RunConfig c = LoadRunConfig(kArmPush);
  c.task.kind = "walk";
  c.task.section.Bind("walk");
  ExpectError([&] { BuildPlanningStack(c, c.planner.horizon); },
              {"task.kind 'walk'", "needs a floating base", "'manipulation'"});
  ExpectError([] { SyncRunner runner(LoadRunConfig(kArmPush, {"estimator.enabled=true"})); },
              {"estimator", "needs a floating base", "'base' is welded"});
  ExpectError(
      [] {
        SyncRunner runner(LoadRunConfig(kArmPush, {"run.predicates=[{kind: upright}]"}));
        runner.Run();
      },
      {"run.predicates[0].kind", "upright needs a floating base"});
}

TEST(ManipulationConfigTest, TheKindHasItsOwnSectionAndOnlyThat) {
  const RunConfig c = LoadRunConfig(kArmPush);
  EXPECT_EQ(c.task.kind, "manipulation");
  const auto* s = c.task.section.get<ManipulationTaskConfig>();
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->effector, "tip");
  EXPECT_EQ(s->object, "block");
  EXPECT_EQ(c.task.object_body(), "block") << "the plant tracks the kind's object";
  ASSERT_EQ(s->target.size(), 2u);
  EXPECT_EQ(s->target[1], 0.125);
  // Copies are deep: another struct with the same values.
  const RunConfig copy = c;
  const auto* t = copy.task.section.get<ManipulationTaskConfig>();
  ASSERT_NE(t, nullptr);
  EXPECT_NE(t, s);
  EXPECT_EQ(t->costs.size(), s->costs.size());
  // The resolved config holds the section and reads back to the same values.
  const std::string yaml = ToYaml(c);
  EXPECT_NE(yaml.find("manipulation:"), std::string::npos) << yaml;
  EXPECT_EQ(yaml.find("gait:"), std::string::npos) << "walk's fields are not this kind's";
  const std::string path = "/tmp/wbmppi_manip_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << yaml;
  const RunConfig again = LoadRunConfig(path);
  std::remove(path.c_str());
  const auto* a = again.task.section.get<ManipulationTaskConfig>();
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->effector, s->effector);
  EXPECT_EQ(a->standoff, s->standoff);
  ASSERT_EQ(a->costs.size(), s->costs.size());
  for (std::size_t i = 0; i < a->costs.size(); ++i) {
    EXPECT_EQ(a->costs[i].residual, s->costs[i].residual);
    EXPECT_EQ(a->costs[i].weight, s->costs[i].weight);
    EXPECT_EQ(a->costs[i].norm, s->costs[i].norm);
  }
}

TEST(ManipulationConfigTest, BadInputNamesTheFieldAndWhatTheModelHas) {
  ExpectError([] { LoadRunConfig(kArmPush, {"task.manipulation.nosuch=1"}); },
              {"arm_push.yaml", "unknown field 'task.manipulation.nosuch'"});
  ExpectError([] { LoadRunConfig(kArmPush, {"task.goals=[{gait: stand}]"}); },
              {"unknown field 'task.goals'"});
  ExpectError([] { LoadRunConfig(kArmPush, {"task.manipulation.costs[0].target=[1]"}); },
              {"task.manipulation.costs[0].target", "allowed 0 or 2"});
  ExpectError([] { LoadRunConfig(kArmPush, {"task.manipulation.costs[2].body=block"}); },
              {"task.manipulation.costs[2].body", "applies only to the object terms"});
  ExpectError([] { LoadRunConfig(kArmPush, {"task.manipulation.costs[0].site=tip"}); },
              {"task.manipulation.costs[0].site", "applies only to effector_position"});
  ExpectError([] { LoadRunConfig(kArmPush, {"task.manipulation.threshold=0"}); },
              {"task.manipulation.threshold"});
  ExpectError([] { BuildArm({"task.manipulation.effector=''"}); },
              {"task.manipulation.effector", "required", "tip"});
  ExpectError([] { BuildArm({"task.manipulation.effector=hand"}); },
              {"task.manipulation.effector", "no site 'hand'", "sites: tip"});
  ExpectError([] { BuildArm({"task.manipulation.object=base"}); },
              {"task.manipulation.object", "'base' is not a free body"});
  ExpectError([] { BuildArm({"task.manipulation.object=''"}); },
              {"task.manipulation.costs[0].residual", "needs an object"});
  ExpectError([] { BuildArm({"task.manipulation.costs[2].scale=[1, 2]"}); },
              {"task.manipulation.costs[2].scale", "allowed 0 or 6"});
}

ManipulationCostTerm Term(ManipulationResidual r, double w, std::vector<double> target = {},
                          std::string body = "", std::string site = "") {
  ManipulationCostTerm t;
  t.residual = r;
  t.weight = w;
  t.target = std::move(target);
  t.body = std::move(body);
  t.site = std::move(site);
  return t;
}

// The arm model with a second free block, "block2", at (0.3, -0.3).
ModelPtr LoadArmWithTwoBlocks() {
  std::ifstream in(kArmModel);
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string second =
      "<body name=\"block2\" pos=\"0.3 -0.3 0.025\"><freejoint/><geom type=\"box\" "
      "size=\"0.025 0.025 0.025\" mass=\"0.1\" contype=\"1\" conaffinity=\"1\"/></body>"
      "</worldbody>";
  xml.replace(xml.find("</worldbody>"), 12, second);
  // The keyframe lists qpos for one block: the second one's 7 are appended.
  const std::string key = "0.45 -0.125 0.025 1 0 0 0\"";
  xml.replace(xml.find(key), key.size(), "0.45 -0.125 0.025 1 0 0 0  0.3 -0.3 0.025 1 0 0 0\"");
  const std::string path = "/tmp/wbmppi_arm2_" + std::to_string(getpid()) + ".xml";
  std::ofstream(path) << xml;
  char error[1000] = "";
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  std::remove(path.c_str());
  EXPECT_TRUE(m) << error;
  return m;
}

TEST(ManipulationTaskTest, ResidualsMatchHandComputedValues) {
  ModelPtr m = LoadArmWithTwoBlocks();
  ASSERT_TRUE(m);
  ManipulationTaskConfig c;
  c.effector = "tip";
  c.object = "block";
  c.target = {0.4, 0.3};
  c.standoff = 0.05;
  using R = ManipulationResidual;
  c.costs = {Term(R::kObjectPosition, 2.0),
             Term(R::kPushPoint, 3.0),
             Term(R::kObjectOrientation, 1.0, {1, 0, 0, 0}),
             Term(R::kEffectorPosition, 1.0, {0.5, 0.0, 0.3}),
             Term(R::kEffectorPosition, 1.0, {0, 0, 0.1}, "", "tip"),  // 0.1 m along its own z
             Term(R::kPosture, 1.0),
             Term(R::kJointVelocity, 1.0),
             Term(R::kEffort, 1.0),
             Term(R::kObjectPosition, 1.0, {0.5, -0.5}, "block2"),  // a second object, its target
             Term(R::kPushPoint, 1.0, {0.5, -0.5}, "block2"),
             Term(R::kObjectVelocity, 1.0, {}, "block2")};
  ManipulationTask task(m.get(), c, RobotConfig{}, "home");
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  // The block at (0.4, 0.1), turned 0.3 rad about z; its target 0.2 m straight along +y.
  double* o = d->qpos + 6;
  o[0] = 0.4, o[1] = 0.1, o[2] = 0.025;
  o[3] = std::cos(0.15), o[4] = 0, o[5] = 0, o[6] = std::sin(0.15);
  d->qpos[1] += 0.2;                            // shoulder_lift 0.2 rad off the keyframe
  d->qvel[2] = 0.7;                             // elbow
  d->qvel[6 + 6] = 0.3, d->qvel[6 + 7] = -0.4;  // block2's linear velocity (after block's 6 dofs)
  mj_forward(m.get(), d.get());
  task.BeginIteration(m.get(), d.get(), 0.0, 10, 0.01);
  EXPECT_NEAR(task.push_direction(1)[0], 0.0, 1e-12);
  EXPECT_NEAR(task.push_direction(1)[1], 1.0, 1e-12);
  double r[kMaxJoints];
  const double* e = d->site_xpos + 3 * mj_name2id(m.get(), mjOBJ_SITE, "tip");
  ASSERT_EQ(task.Residual(0, d.get(), r), 2);
  EXPECT_NEAR(r[0], 0.0, 1e-12);
  EXPECT_NEAR(r[1], -0.2, 1e-12);
  // Push point: 0.05 m behind the block on the line from the target, at its centre height.
  ASSERT_EQ(task.Residual(1, d.get(), r), 3);
  const double push_point[3] = {0.4, 0.05, 0.025};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r[i], e[i] - push_point[i], 1e-12);
  // Orientation from the identity: 0.3 rad about world z.
  ASSERT_EQ(task.Residual(2, d.get(), r), 3);
  EXPECT_NEAR(r[0], 0.0, 1e-9);
  EXPECT_NEAR(r[1], 0.0, 1e-9);
  EXPECT_NEAR(r[2], 0.3, 1e-9);
  ASSERT_EQ(task.Residual(3, d.get(), r), 3);
  EXPECT_NEAR(r[0], e[0] - 0.5, 1e-12);
  EXPECT_NEAR(r[1], e[1], 1e-12);
  EXPECT_NEAR(r[2], e[2] - 0.3, 1e-12);
  // A target 0.1 m along the tip site's own z axis: the residual is minus that axis x 0.1.
  ASSERT_EQ(task.Residual(4, d.get(), r), 3);
  const double* z = d->site_xmat + 9 * mj_name2id(m.get(), mjOBJ_SITE, "tip");
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r[i], -0.1 * z[3 * i + 2], 1e-12);
  ASSERT_EQ(task.Residual(5, d.get(), r), 6);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(r[i], i == 1 ? 0.2 : 0.0, 1e-12) << i;
  ASSERT_EQ(task.Residual(6, d.get(), r), 6);
  EXPECT_EQ(r[2], 0.7);
  // Effort: the position servo's joint torque kp (u - q) = 2000 x -0.2 = -400 N m, within its
  // force range of 150 N m (the joint's damping is not the servo's).
  ASSERT_EQ(task.Residual(7, d.get(), r), 6);
  EXPECT_NEAR(r[1], std::clamp(2000 * (d->ctrl[1] - d->qpos[1]), -150.0, 150.0), 1e-9);
  EXPECT_EQ(r[1], -150.0);
  // The second block at (0.3, -0.3), its own target (0.5, -0.5): the line is diagonal.
  ASSERT_EQ(task.Residual(8, d.get(), r), 2);
  EXPECT_NEAR(r[0], -0.2, 1e-12);
  EXPECT_NEAR(r[1], 0.2, 1e-12);
  const double h = std::sqrt(0.5);
  EXPECT_NEAR(task.push_direction(9)[0], h, 1e-12);
  EXPECT_NEAR(task.push_direction(9)[1], -h, 1e-12);
  ASSERT_EQ(task.Residual(9, d.get(), r), 3);
  EXPECT_NEAR(r[0], e[0] - (0.3 - 0.05 * h), 1e-12);
  EXPECT_NEAR(r[1], e[1] - (-0.3 + 0.05 * h), 1e-12);
  EXPECT_NEAR(r[2], e[2] - 0.025, 1e-12);
  ASSERT_EQ(task.Residual(10, d.get(), r), 2);
  EXPECT_EQ(r[0], 0.3);
  EXPECT_EQ(r[1], -0.4);
  // The stage cost is the weighted sum of the terms' norms (quadratic, unit scales).
  ManipulationTaskConfig two = c;
  two.costs = {c.costs[0], c.costs[1]};
  ManipulationTask sum(m.get(), two, RobotConfig{}, "home");
  sum.BeginIteration(m.get(), d.get(), 0.0, 10, 0.01);
  double expected = 2.0 * 0.2 * 0.2;
  for (int i = 0; i < 3; ++i) expected += 3.0 * (e[i] - push_point[i]) * (e[i] - push_point[i]);
  EXPECT_NEAR(sum.StageCost(m.get(), d.get(), 1), expected, 1e-9);
  // The block at its target: the push direction stays the last one.
  o[1] = 0.3;
  mj_forward(m.get(), d.get());
  task.BeginIteration(m.get(), d.get(), 0.0, 10, 0.01);
  EXPECT_NEAR(task.push_direction(1)[1], 1.0, 1e-12);
  // Scoring and the one phase: reached once the block is within the threshold of its target.
  EXPECT_EQ(task.scoring().phases, 1);
  EXPECT_EQ(task.scoring().box_target[1], 0.3);
  EXPECT_EQ(task.goals().completed(), 0);
  task.Observe(d->qpos, 0.0);
  EXPECT_EQ(task.goals().completed(), 1);
  // A term's own body must be a free body, with its own target.
  ManipulationTaskConfig bad = c;
  bad.costs = {Term(R::kObjectPosition, 1.0, {0.5, -0.5}, "base")};
  ExpectError([&] { ManipulationTask(m.get(), bad, RobotConfig{}, "home"); },
              {"task.manipulation.costs[0].body", "'base' is not a free body", "block2"});
  bad.costs = {Term(R::kObjectPosition, 1.0, {}, "block2")};
  ExpectError([&] { ManipulationTask(m.get(), bad, RobotConfig{}, "home"); },
              {"task.manipulation.costs[0].target", "required"});
  bad.costs = {Term(R::kEffectorPosition, 1.0, {0, 0, 0}, "", "elbow_site")};
  ExpectError([&] { ManipulationTask(m.get(), bad, RobotConfig{}, "home"); },
              {"task.manipulation.costs[0].site", "no site 'elbow_site'", "tip"});
}

TEST(ManipulationTaskTest, NoAllocationInBeginIterationOrStageCost) {
  ModelPtr m = LoadArm();
  const RunConfig rc = LoadRunConfig(kArmPush);
  ManipulationTask task(m.get(), *rc.task.section.get<ManipulationTaskConfig>(), RobotConfig{},
                        "home");
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  mj_forward(m.get(), d.get());
  double cost = 0;
  testing::AllocationCounter counter;
  for (int k = 0; k < 10; ++k) {
    task.BeginIteration(m.get(), d.get(), 0.0, 50, 0.01);
    for (int step = 1; step <= 50; ++step) cost += task.StageCost(m.get(), d.get(), step);
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_GT(cost, 0);
}

}  // namespace
}  // namespace wbmppi
