#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "wbmppi/config/config_error.h"
#include "wbmppi/config/run_config.h"
#include "wbmppi/loop/sync_runner.h"

namespace wbmppi {
namespace {

const std::string kWalk = std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml";

// Expects LoadRunConfig to throw a ConfigError whose message contains every fragment.
void ExpectError(const std::string& path, const std::vector<std::string>& sets,
                 const std::vector<std::string>& fragments) {
  try {
    LoadRunConfig(path, sets);
    FAIL() << "no error for " << path;
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    for (const auto& f : fragments)
      EXPECT_NE(msg.find(f), std::string::npos) << msg << "\nlacks: " << f;
  }
}

std::string TempFile(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/wbmppi_cfg_" + std::to_string(getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ConfigTest, ShippedWalkConfigLoadsWithThePapersValues) {
  const RunConfig c = LoadRunConfig(kWalk);
  EXPECT_EQ(c.planner.samples, 30);
  EXPECT_EQ(c.planner.horizon, 40);
  EXPECT_EQ(c.planner.knots, 4);
  EXPECT_EQ(c.planner.interpolation, Interpolation::kCubic);
  EXPECT_DOUBLE_EQ(c.planner.lambda, 0.1);
  ASSERT_EQ(c.task.goals.size(), 3u);
  EXPECT_DOUBLE_EQ(c.task.goals[1].position[0], 1.0);
  EXPECT_EQ(c.model.planner.front(), '/');  // resolved to an absolute path
}

TEST(ConfigTest, OverridesSetNestedAndListFields) {
  const RunConfig c =
      LoadRunConfig(kWalk, {"planner.samples=12", "task.goals[1].speed=0.25",
                            "task.goals.2.position=[2, 1, 0.27]", "run.push.enabled=true"});
  EXPECT_EQ(c.planner.samples, 12);
  EXPECT_DOUBLE_EQ(c.task.goals[1].speed, 0.25);
  EXPECT_DOUBLE_EQ(c.task.goals[2].position[1], 1.0);
  EXPECT_TRUE(c.run.push.enabled);
}

TEST(ConfigTest, ResolvedConfigRoundTrips) {
  const RunConfig a = LoadRunConfig(kWalk, {"planner.lambda=0.2", "planner.interpolation=linear"});
  const std::string path = TempFile("resolved.yaml", ToYaml(a));
  const RunConfig b = LoadRunConfig(path);
  EXPECT_EQ(ToYaml(a), ToYaml(b));
  EXPECT_DOUBLE_EQ(b.planner.lambda, 0.2);
  std::remove(path.c_str());
}

TEST(ConfigTest, ResolvedDoublesAreTheShortestTextThatReadsBack) {
  // 0.1 used to be written as 0.10000000000000001.
  const RunConfig a = LoadRunConfig(kWalk, {"planner.lambda=0.1", "planner.sigma=[0.06,0.2,0.2]"});
  const std::string yaml = ToYaml(a);
  EXPECT_NE(yaml.find("lambda: 0.1\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("sigma: [0.06, 0.2, 0.2]"), std::string::npos) << yaml;
  EXPECT_EQ(yaml.find("0000000000"), std::string::npos) << yaml;
  for (double x : {0.1, 1.0 / 3.0, 2e5, 1e-9, -0.0125, 1e300, 6.02214076e23})
    EXPECT_EQ(std::stod(ShortestDouble(x)), x) << ShortestDouble(x);
  EXPECT_EQ(ShortestDouble(0.1), "0.1");
}

TEST(ConfigTest, OutOfRangeValuesNameFieldAndRange) {
  ExpectError(kWalk, {"task.goals[1].settle_hold=true"},
              {"task.goals[1].settle_hold", "applies only to a phase with done_when: box"});
  ExpectError(kWalk, {"task.goals[1].face=heading", "task.goals[1].done_when=box"},
              {"task.goals[1].face", "done_when: robot"});
  ExpectError(kWalk, {"task.goals[1].face=heading", "task.goals[1].heading_threshold=0"},
              {"task.goals[1].heading_threshold", "[0.1, 180]"});
  ExpectError(kWalk, {"task.goals[1].heading=90"},
              {"task.goals[1].heading", "applies only to a phase with face: heading"});
  ExpectError(kWalk, {"planner.samples=0"}, {"walk.yaml", "planner.samples", "[1, 100000]"});
  ExpectError(kWalk, {"planner.lambda=-1"}, {"planner.lambda", "-1", "allowed range"});
  ExpectError(kWalk, {"planner.knots=1"}, {"planner.knots", "[2, horizon]", "cubic"});
  ExpectError(kWalk, {"planner.algorithm=ilqr"},
              {"planner.algorithm", "mppi", "predictive_sampling", "cem", "annealed_mppi"});
  ExpectError(kWalk, {"planner.cem.elite_fraction=0"}, {"planner.cem.elite_fraction"});
  ExpectError(kWalk, {"planner.annealed.iterations=0"},
              {"planner.annealed.iterations", "[1, 100]"});
  ExpectError(kWalk, {"planner.knots=50"}, {"planner.knots", "horizon = 40"});
  ExpectError(kWalk, {"planner.horizon=abc"}, {"planner.horizon", "not an integer"});
  ExpectError(kWalk, {"planner.dt=nan"}, {"planner.dt", "not a finite number"});
  ExpectError(kWalk, {"task.gait.duty=1.5"}, {"task.gait.duty", "[0.5, 0.95]"});
  ExpectError(kWalk, {"task.goals[0].position=[1, 2]"}, {"task.goals[0].position", "allowed 3"});
}

TEST(ConfigTest, BadBridgeAndSafetyValuesAreRejected) {
  ExpectError(kWalk, {"bridge.safety.tilt_max_rad=2"},
              {"bridge.safety.tilt_max_rad", "[0.05, 1.57]"});
  ExpectError(kWalk, {"bridge.safety.state_timeout_s=0"}, {"bridge.safety.state_timeout_s"});
  ExpectError(kWalk, {"bridge.robot.command_timeout_s=-1"}, {"bridge.robot.command_timeout_s"});
  ExpectError(kWalk, {"bridge.robot.state_drop_probability=1"},
              {"bridge.robot.state_drop_probability", "[0, 0.95]"});
  ExpectError(kWalk, {"bridge.controller.kp=[2000]"}, {"bridge.controller.kp[0]", "[0, 1000]"});
  ExpectError(kWalk, {"bridge.safty.hold_s=1"}, {"unknown field 'bridge.safty'"});
}

TEST(ConfigTest, UnknownFieldsAndNamesAreRejected) {
  ExpectError(kWalk, {"planner.sampels=3"}, {"unknown field 'planner.sampels'", "samples"});
  ExpectError(kWalk, {"planner.interpolation=quintic"},
              {"planner.interpolation", "'quintic'", "direct, zero, linear, cubic"});
  ExpectError(kWalk, {"task.costs[0].residual=height"},
              {"task.costs[0].residual", "base_position"});
  ExpectError(kWalk, {"task.goals[0].gait=gallop"}, {"task.goals[0].gait", "stand, trot"});
  ExpectError(kWalk, {"run.stop_on_fall=maybe"}, {"run.stop_on_fall", "true, false"});
  ExpectError(kWalk, {"task.goals[7].speed=1"}, {"index 7", "[0, 3)"});
  ExpectError(kWalk, {"planner.samples"}, {"expected key.path=value"});
  ExpectError(kWalk, {"task.kind=dance"},
              {"walk.yaml", "field 'task.kind'", "'dance' is not a registered task kind", "walk"});
}

TEST(ConfigTest, TaskErrorsOfTheWalksTermsAndPredicatesNameFieldAndModel) {
  // A body the planner model lacks (the term) and the plant model lacks (the predicate), and a
  // predicate without its target: each names the field and, for names, what the model has.
  const std::string reach = std::string(WBMPPI_SOURCE_DIR) + "/configs/humanoid_reach.yaml";
  try {
    SyncRunner runner(LoadRunConfig(reach, {"task.costs[7].body=right_glove"}));
    runner.Run();
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("task.costs[7].body"), std::string::npos) << msg;
    EXPECT_NE(msg.find("right_hand"), std::string::npos) << msg;
  }
  try {
    SyncRunner runner(LoadRunConfig(reach, {"run.predicates[0].body=right_glove"}));
    runner.Run();
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("run.predicates[0].body"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'right_glove'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("right_hand"), std::string::npos) << msg;
  }
  ExpectError(reach, {"run.predicates[0].target=[]"},
              {"humanoid_reach.yaml", "run.predicates[0].target", "within needs 2"});
  ExpectError(reach, {"task.costs[7].target=[0.4]"}, {"task.costs[7].target", "allowed 3"});
  ExpectError(kWalk, {"task.costs[0].body=trunk"},
              {"task.costs[0].body", "applies only to body_position"});
  ExpectError(kWalk, {"task.goals[1].realign_distance=0.2"},
              {"task.goals[1].realign_distance", "applies only to a phase with target: box"});
}

TEST(ConfigTest, MissingAndMalformedFiles) {
  ExpectError("/nonexistent/walk.yaml", {}, {"/nonexistent/walk.yaml", "not found"});
  const std::string bad = TempFile("bad.yaml", "planner: {samples: 3\nrun: [\n");
  ExpectError(bad, {}, {bad, "malformed YAML", "line"});
  const std::string list = TempFile("list.yaml", "- 1\n- 2\n");
  ExpectError(list, {}, {list, "top level must be a mapping"});
  const std::string cost =
      TempFile("cost.yaml", "task:\n  costs:\n    - {residual: orientation, scale: [1, 2]}\n");
  ExpectError(cost, {}, {"task.costs[0].scale", "allowed 0 or 1"});
  for (const auto& p : {bad, list, cost}) std::remove(p.c_str());
}

TEST(ConfigTest, AConfigWithoutModelFilesNamesTheFieldsToGive) {
  // No robot is the default: a config names its MJCF files.
  const std::string none = TempFile("no_model.yaml", "run: {duration_s: 1}\n");
  ExpectError(none, {}, {none, "model.planner", "is required", "model.file"});
  const std::string half =
      TempFile("half_model.yaml", "model: {planner: ../models/go1/flat_planner.xml}\n");
  ExpectError(half, {}, {half, "model.plant", "is required"});
  EXPECT_NO_THROW(LoadRunConfig(
      none, {"model.file=" + std::string(WBMPPI_SOURCE_DIR) + "/models/go1/flat.xml"}));
  for (const auto& p : {none, half}) std::remove(p.c_str());
}

TEST(ConfigTest, MissingOrMalformedModelsAreReported) {
  RunConfig c = LoadRunConfig(kWalk, {"model.plant=/nonexistent/plant.xml"});
  try {
    SyncRunner runner(c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("plant model '/nonexistent/plant.xml'"),
              std::string::npos);
  }
  const std::string xml =
      TempFile("bad.xml", "<mujoco><worldbody><body><geom type='sphere'/></body>");
  c = LoadRunConfig(kWalk, {"model.planner=" + xml});
  try {
    SyncRunner runner(c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("planner model '" + xml + "'"), std::string::npos)
        << e.what();
  }
  c = LoadRunConfig(kWalk, {"model.keyframe=crouch"});
  EXPECT_THROW(SyncRunner{c}, ConfigError);
  std::remove(xml.c_str());
}

}  // namespace
}  // namespace wbmppi

namespace wbmppi {
namespace {

const std::string kPush = std::string(WBMPPI_SOURCE_DIR) + "/configs/box_push_forward.yaml";

TEST(ConfigTest, BadSceneAndGoalValuesAreRejected) {
  ExpectError(kPush, {"scene.box.size=[0.36, -0.1, 0.36]"}, {"scene.box.size[1]", "[0.02, 5]"});
  ExpectError(kPush, {"scene.box.mass=0"}, {"scene.box.mass", "[0.01, 1000]"});
  ExpectError(kPush, {"scene.box.position=[1]"}, {"scene.box.position", "allowed 2"});
  ExpectError(kPush, {"scene.terrain.roughness=1.0"}, {"scene.terrain.roughness", "[0, 0.3]"});
  ExpectError(kPush, {"scene.stairs.rise=0.5"}, {"scene.stairs.rise", "[0, 0.4]"});
  ExpectError(kPush, {"task.pitch_reference=terrain"},
              {"task.pitch_reference", "gait.terrain_aware: true"});
  ExpectError(kPush, {"task.pitch_reference=slope"}, {"task.pitch_reference", "goal, terrain"});
  ExpectError(kPush, {"task.box_target=[1, 2, 3]"}, {"task.box_target", "allowed 2"});
  ExpectError(kPush, {"task.goals[1].target=table"}, {"task.goals[1].target", "fixed, box, hold"});
  ExpectError(kPush, {"task.goals[1].done_when=never"}, {"task.goals[1].done_when", "robot, box"});
  ExpectError(kPush, {"run.success=maybe"}, {"run.success", "final_goal, all_phases, box"});
  // A box on top of the robot's start pose is caught when the scene is built.
  const RunConfig c = LoadRunConfig(kPush, {"scene.box.position=[0.2, 0.1]"});
  try {
    SyncRunner runner(c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("scene.box.position"), std::string::npos) << e.what();
  }
  // A box task on a scene without a box.
  const RunConfig flat = LoadRunConfig(
      kPush, {"model.planner=" + std::string(WBMPPI_SOURCE_DIR) + "/models/go1/flat_planner.xml",
              "model.plant=" + std::string(WBMPPI_SOURCE_DIR) + "/models/go1/flat_plant.xml"});
  EXPECT_THROW(SyncRunner{flat}, ConfigError);
}

}  // namespace
}  // namespace wbmppi
