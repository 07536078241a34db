// Robots other than the Go1, from an MJCF and a YAML file: XQuad (models/xquad, a heavier
// quadruped whose hind knees bend forwards) and MuJoCo's humanoid as Debian's libmujoco-samples
// installs it (torque motors, six-joint legs, its pose from the config's model.keyframes).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "wbmppi/config/config_error.h"
#include "wbmppi/config/run_config.h"
#include "wbmppi/loop/planning_stack.h"
#include "wbmppi/plant/mujoco_model.h"
#include "wbmppi/plant/simulated_plant.h"
#include "wbmppi/robot/robot_description.h"
#include "wbmppi/task/leg_terms.h"
#include "wbmppi/task/walk_task.h"

namespace wbmppi {
namespace {

const std::string kConfigs = std::string(WBMPPI_SOURCE_DIR) + "/configs/";

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// XQuad's legs as the model has them: the front knees bend backwards and the hind knees
// forwards (the keyframe's knee signs), 0.30 / 0.33 m links (MJCF offsets), each leg's stance
// depth the forward kinematics of its standing angles; trotting in place, every stance foot is
// straight below its hip at that depth, and the hind knees' targets stay positive.
TEST(XQuadTest, KneeDirectionsLengthsAndTheTrotComeFromTheModel) {
  const RunConfig config = LoadRunConfig(kConfigs + "xquad_walk.yaml");
  ModelPtr m = LoadPlannerModel(config);
  const RobotDescription robot = RobotDescription::FromModel(m.get(), config.robot, "test");
  ASSERT_EQ(robot.feet(), 4);
  const GaitModel g = ResolveGait(config.task.gait, m.get(), robot, config.model.keyframe);
  ASSERT_EQ(g.legs.size(), 4u) << g.no_trot;
  for (int leg = 0; leg < 4; ++leg) {
    const TrotLeg& l = g.legs[leg];
    EXPECT_EQ(l.knee, leg < 2 ? -1.0 : 1.0) << leg;
    EXPECT_NEAR(l.thigh_length, 0.30, 1e-12);
    EXPECT_NEAR(l.calf_length, 0.33, 1e-12);
    EXPECT_NEAR(l.stance_height, 0.30 * std::cos(0.5) + 0.33 * std::cos(0.5), 1e-12);
  }
  WalkTask task(m.get(), config.task, 40, config.robot, config.model.keyframe);
  const TrotGait& gait = task.gait();
  for (double t = 0; t < 1.0; t += 0.05) {
    const JointTargets q = gait.Targets(t, 0.0);
    for (int leg = 0; leg < 4; ++leg) {
      const TrotLeg& l = gait.leg(leg);
      const double calf = q[l.actuator[2]];
      EXPECT_EQ(calf > 0, leg >= 2) << "leg " << leg << " t " << t;
      const auto p = LegFk(q[l.actuator[1]], calf, l.thigh_length, l.calf_length);
      EXPECT_NEAR(p[0], 0.0, 1e-9);
      if (gait.InStance(leg, t)) {
        EXPECT_NEAR(p[1], l.stance_height, 1e-9);
      }
    }
  }
}

// The humanoid: read from Debian's install, its standing keyframe added by the config, 21 torque
// motors (effort = gear * ctrl), four foot geoms (two per foot) on six-joint legs. A trot phase
// on a "leg" with no knee (the head named as a foot), an unknown foot and a keyframe of the wrong
// size are rejected naming the field and what the model has.
TEST(HumanoidTest, TorqueMotorsConfigKeyframeAndWhatItCannotDo) {
  const RunConfig config = LoadRunConfig(kConfigs + "humanoid_stand.yaml");
  ModelPtr m = LoadPlannerModel(config);
  EXPECT_EQ(m->nu, 21);
  const int key = KeyframeId(m.get(), "stand", "planner");
  EXPECT_EQ(m->key_qpos[key * m->nq + 2], 1.285);
  const RobotDescription robot = RobotDescription::FromModel(m.get(), config.robot, "test");
  EXPECT_EQ(robot.joints(), 21);
  EXPECT_EQ(robot.feet(), 4);
  const int hip = mj_name2id(m.get(), mjOBJ_ACTUATOR, "right_hip_y");
  ASSERT_GE(hip, 0);
  for (int i = 0; i < robot.joints(); ++i) {
    EXPECT_FALSE(robot.servo[i]) << i;
    EXPECT_EQ(robot.torque_per_ctrl[i], m->actuator_gear[6 * i]) << i;
  }
  EXPECT_EQ(robot.torque_per_ctrl[hip], 120.0);
  LegTerms legs(m.get(), robot, config.task.gait, "stand", 10);
  EXPECT_EQ(legs.gait().legs(), 4) << legs.gait().model().no_trot;
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), key);
  d->ctrl[hip] = 0.25;
  double r[kMaxJoints];
  ASSERT_EQ(legs.Residual(WalkResidual::kEffort, d.get(), 0, r), 21);
  for (int i = 0; i < 21; ++i) EXPECT_EQ(r[i], i == hip ? 30.0 : 0.0) << i;
  ASSERT_EQ(legs.Residual(WalkResidual::kPosture, d.get(), 0, r), 21);
  for (int i = 0; i < 21; ++i) EXPECT_EQ(r[i], 0.0) << i;

  const std::string trot = ErrorOf([&] {
    RunConfig c = LoadRunConfig(
        kConfigs + "humanoid_stand.yaml",
        {"task.goals=[{position: [1, 0, 1.28], gait: trot, speed: 0.3}]", "robot.feet=[head]"});
    WalkTask t(m.get(), c.task, 40, c.robot, c.model.keyframe);
  });
  EXPECT_NE(trot.find("task.goals[0].gait"), std::string::npos) << trot;
  EXPECT_NE(trot.find("cannot"), std::string::npos) << trot;
  EXPECT_NE(trot.find("no actuated hinge about the root's y axis on its knee body 'head'"),
            std::string::npos)
      << trot;
  const std::string foot = ErrorOf([&] {
    RunConfig c = LoadRunConfig(kConfigs + "humanoid_stand.yaml", {"robot.feet=[left_hoof]"});
    RobotDescription::FromModel(m.get(), c.robot, "test");
  });
  EXPECT_NE(foot.find("robot.feet"), std::string::npos) << foot;
  EXPECT_NE(foot.find("left_left_foot"), std::string::npos) << foot;  // what the model has
  const std::string pose = ErrorOf([&] {
    LoadPlannerModel(LoadRunConfig(kConfigs + "humanoid_stand.yaml",
                                   {"model.keyframes=[{name: stand, qpos: [0, 0, 1]}]"}));
  });
  EXPECT_NE(pose.find("humanoid.xml"), std::string::npos) << pose;
  EXPECT_NE(pose.find("qpos"), std::string::npos) << pose;
}

// The humanoid's six-joint legs read from the model's chain: hip flexion, knee and ankle pitch
// from the foot body up; the links from the joint anchors (0.383 m hip to knee, 0.33 m knee to
// ankle, humanoid.xml's offsets); the knee flexes forwards (its range). Applied to the model, the
// targets of a trot at 0.3 m/s put each ankle where TrotGait::Foot says, below its hip joint in
// the trunk's frame, and keep each foot at its standing pitch (level): MuJoCo's own kinematics,
// not the gait's, are the check.
// MuJoCo's humanoid's feet, hip flexions and ankle pitches, right then left.
constexpr const char* kFeet[2] = {"right_foot", "left_foot"};
constexpr const char* kHips[2] = {"right_hip_y", "left_hip_y"};
constexpr const char* kAnkles[2] = {"right_ankle_y", "left_ankle_y"};

TEST(HumanoidTest, SixJointLegsTrotWithTheAnkleWhereTheGaitPutsItAndTheFootLevel) {
  const RunConfig config =
      LoadRunConfig(kConfigs + "humanoid_stand.yaml",
                    {"task.gait.stance_height=0.66", "task.gait.phase_offsets=[0, 0, 0.5, 0.5]"});
  ModelPtr m = LoadPlannerModel(config);
  const RobotDescription robot = RobotDescription::FromModel(m.get(), config.robot, "test");
  const GaitModel g = ResolveGait(config.task.gait, m.get(), robot, config.model.keyframe);
  ASSERT_EQ(g.legs.size(), 4u) << g.no_trot;
  auto actuator = [&](const char* name) { return mj_name2id(m.get(), mjOBJ_ACTUATOR, name); };
  for (int leg = 0; leg < 4; ++leg) {
    const TrotLeg& l = g.legs[leg];
    const std::string side = leg < 2 ? "right_" : "left_";
    EXPECT_EQ(l.actuator[0], -1);
    EXPECT_EQ(l.actuator[1], actuator((side + "hip_y").c_str())) << leg;
    EXPECT_EQ(l.actuator[2], actuator((side + "knee").c_str())) << leg;
    EXPECT_EQ(l.ankle, actuator((side + "ankle_y").c_str())) << leg;
    EXPECT_NEAR(l.thigh_length, 0.383, 1e-9);
    EXPECT_NEAR(l.calf_length, 0.33, 1e-9);
    EXPECT_EQ(l.knee, 1.0);
    EXPECT_EQ(l.foot_pitch, 0.0);
  }
  const TrotGait gait(config.task.gait, g);
  DataPtr d(mj_makeData(m.get()));
  const int key = KeyframeId(m.get(), "stand", "planner");
  for (double t = 0; t < 0.8; t += 0.05) {
    mj_resetDataKeyframe(m.get(), d.get(), key);
    const JointTargets q = gait.Targets(t, 0.3);
    for (int i = 0; i < robot.joints(); ++i) d->qpos[robot.joint_qpos[i]] = q[i];
    mj_kinematics(m.get(), d.get());
    const double* trunk = d->xmat + 9 * robot.root_body;
    for (int foot = 0; foot < 2; ++foot) {
      const int leg = 2 * foot;  // the first of the foot's two geoms
      const double* hip = d->xanchor + 3 * mj_name2id(m.get(), mjOBJ_JOINT, kHips[foot]);
      const double* ankle = d->xanchor + 3 * mj_name2id(m.get(), mjOBJ_JOINT, kAnkles[foot]);
      double world[3], rel[3];
      mju_sub3(world, ankle, hip);
      mju_mulMatTVec(rel, trunk, world, 3, 3);
      const auto want = gait.Foot(leg, t, 0.3);
      EXPECT_NEAR(rel[0], want[0], 1e-9) << "t " << t << " foot " << foot;
      EXPECT_NEAR(-rel[2], want[1], 1e-9) << "t " << t << " foot " << foot;
      // The foot's x axis (heel to toe) stays in the trunk's horizontal plane.
      const double* f = d->xmat + 9 * mj_name2id(m.get(), mjOBJ_BODY, kFeet[foot]);
      EXPECT_NEAR(f[6], 0.0, 1e-9) << "t " << t << " foot " << foot;
    }
  }
}

// configs/humanoid_walk.yaml's planner model, its robot and its gait resolved from the model.
class HumanoidGaitTest : public ::testing::Test {
 protected:
  const RunConfig config = LoadRunConfig(kConfigs + "humanoid_walk.yaml");
  const ModelPtr model = LoadPlannerModel(config);
  const mjModel* m = model.get();
  const RobotDescription robot = RobotDescription::FromModel(m, config.robot, "test");
  const GaitModel g = ResolveGait(config.task.gait, m, robot, config.model.keyframe);
};

// task.gait.lateral_feedback: a six-joint leg steps sideways with its hip roll (hip_x) and keeps
// the sole level with its ankle roll (ankle_x). Checked with MuJoCo's kinematics: the ankle lies
// the gait's lateral stride to the side of where it stands, at the stride's depth below the hip,
// and the foot stays level, over a whole cycle.
TEST_F(HumanoidGaitTest, SixJointLegsStepSidewaysWithTheHipRollAndKeepTheSoleLevel) {
  ASSERT_EQ(g.legs.size(), 4u) << g.no_trot;
  auto actuator = [&](const std::string& name) {
    return mj_name2id(m, mjOBJ_ACTUATOR, name.c_str());
  };
  for (int leg = 0; leg < 4; ++leg) {
    const std::string side = leg < 2 ? "right_" : "left_";
    EXPECT_EQ(g.legs[leg].hip_roll, actuator(side + "hip_x")) << leg;
    EXPECT_EQ(g.legs[leg].ankle_roll, actuator(side + "ankle_x")) << leg;
    EXPECT_NEAR(std::abs(g.legs[leg].hip_roll_x), 1.0, 1e-9) << leg;
    EXPECT_NEAR(std::abs(g.legs[leg].ankle_roll_x), 1 / std::sqrt(1.25), 1e-6) << leg;
  }
  const TrotGait gait(config.task.gait, g);
  DataPtr d(mj_makeData(m));
  const int key = KeyframeId(m, "stand", "planner");
  // Hip-to-ankle vector in the trunk's frame for targets q.
  auto ankle_from_hip = [&](const JointTargets& q, int foot, double* rel) {
    mj_resetDataKeyframe(m, d.get(), key);
    for (int i = 0; i < robot.joints(); ++i) d->qpos[robot.joint_qpos[i]] = q[i];
    mj_kinematics(m, d.get());
    const double* hip = d->xanchor + 3 * mj_name2id(m, mjOBJ_JOINT, kHips[foot]);
    const double* ankle = d->xanchor + 3 * mj_name2id(m, mjOBJ_JOINT, kAnkles[foot]);
    double world[3];
    mju_sub3(world, ankle, hip);
    mju_mulMatTVec(rel, d->xmat + 9 * robot.root_body, world, 3, 3);
  };
  const double lateral = 0.3;  // [m/s] to the left
  int moved = 0;
  for (double t = 0; t < 0.8; t += 0.05) {
    for (int foot = 0; foot < 2; ++foot) {
      const int leg = 2 * foot;
      double stand[3], rel[3];
      ankle_from_hip(gait.Targets(t, 0.0), foot, stand);
      ankle_from_hip(gait.Targets(t, 0.0, nullptr, 0.0, lateral), foot, rel);
      const double dy = gait.Foot(leg, t, lateral)[0];
      // The roll also carries the shin's 1 cm sideways offset from the hip: up or down by at most
      // 0.01 m x sin(0.11 rad) = 1.1 mm, sideways by 0.01 (1 - cos 0.11) = 0.06 mm.
      EXPECT_NEAR(rel[1] - stand[1], dy, 1e-4) << "t " << t << " foot " << foot;
      EXPECT_NEAR(rel[0], stand[0], 1e-9) << "t " << t << " foot " << foot;
      EXPECT_NEAR(-rel[2], gait.Foot(leg, t, 0.0)[1], 1.5e-3) << "t " << t << " foot " << foot;
      moved += std::abs(dy) > 0.01;
      // Level across the foot to 0.03 degrees; along it within the second-order tilt of the
      // ankle's leaning roll axis (x component c = 0.894, z s = 0.447): s c (1 - cos psi), at most
      // 0.0034 for the largest roll psi = 0.122 rad of this stride.
      const double* f = d->xmat + 9 * mj_name2id(m, mjOBJ_BODY, kFeet[foot]);
      EXPECT_NEAR(f[7], 0.0, 5e-4) << "sole level across the foot, t " << t;
      EXPECT_NEAR(f[6], 0.0, 0.004) << "sole level along the foot, t " << t;
    }
  }
  EXPECT_GT(moved, 10);  // the feet really stepped sideways
}

// task.gait.turn_gain: a six-joint leg turns its foot about the hip with its hip rotation, hip_z,
// as it moves it along its stride. Checked with MuJoCo's kinematics: each foot's heading
// relative to the trunk is the gait's turning profile over a cycle, while the stride's other
// joints are those of the straight step.
TEST_F(HumanoidGaitTest, SixJointLegsTurnTheirFeetWithTheHipRotation) {
  ASSERT_EQ(g.legs.size(), 4u) << g.no_trot;
  for (int leg = 0; leg < 4; ++leg) {
    const std::string side = leg < 2 ? "right_" : "left_";
    EXPECT_EQ(g.legs[leg].hip_yaw, mj_name2id(m, mjOBJ_ACTUATOR, (side + "hip_z").c_str()));
  }
  const TrotGait gait(config.task.gait, g);
  DataPtr d(mj_makeData(m));
  const int key = KeyframeId(m, "stand", "planner");
  const double rate = 0.5;  // [rad/s], counter-clockwise
  int turned = 0;
  for (double t = 0; t < 0.8; t += 0.05) {
    const JointTargets q = gait.Targets(t, 0.2, nullptr, 0.0, 0.0, rate);
    const JointTargets straight = gait.Targets(t, 0.2);
    mj_resetDataKeyframe(m, d.get(), key);
    for (int i = 0; i < robot.joints(); ++i) d->qpos[robot.joint_qpos[i]] = q[i];
    mj_kinematics(m, d.get());
    const double* trunk = d->xmat + 9 * robot.root_body;
    for (int foot = 0; foot < 2; ++foot) {
      const double* f = d->xmat + 9 * mj_name2id(m, mjOBJ_BODY, kFeet[foot]);
      const double ahead[3] = {f[0], f[3], f[6]};  // the foot's x axis in the world
      double rel[3];
      mju_mulMatTVec(rel, trunk, ahead, 3, 3);
      const double want = gait.Foot(2 * foot, t, rate)[0];
      EXPECT_NEAR(std::atan2(rel[1], rel[0]), want, 1e-9) << "t " << t << " foot " << foot;
      turned += std::abs(want) > 0.02;
    }
    for (int i = 0; i < robot.joints(); ++i) {
      const bool yaw = i == g.legs[0].hip_yaw || i == g.legs[2].hip_yaw;
      if (!yaw) {
        EXPECT_EQ(q[i], straight[i]) << "joint " << i << " t " << t;
      }
    }
  }
  EXPECT_GT(turned, 10);
}

// robot.motor_pd: each motor becomes a joint PD servo with the motor's own torque limit. The
// joint torque (actuator force x gear) is kp (u - q) - kd qdot below the limit and gear x 1 N m
// (ctrlrange [-1, 1], gain 1) above it; the keyframe's ctrl holds the standing angles; the robot
// description reads the servo's gains in joint units; a list of the wrong length is rejected.
// The config gives its gains by rule: kp 4 x the gear (the hip's 120), kd kp/50.
TEST(HumanoidTest, MotorPdTurnsTheMotorsIntoJointServosWithTheirOwnTorqueLimit) {
  const RunConfig config = LoadRunConfig(kConfigs + "humanoid_stand_pd.yaml");
  ASSERT_EQ(config.robot.motor_pd.kp_per_gear, 4.0);
  ASSERT_EQ(config.robot.motor_pd.kd_per_kp, 0.02);
  ModelPtr m = LoadPlannerModel(config);
  const int hip = mj_name2id(m.get(), mjOBJ_ACTUATOR, "right_hip_y");
  const int joint = m->actuator_trnid[2 * hip];
  const int qadr = m->jnt_qposadr[joint], dof = m->jnt_dofadr[joint];
  const double kp = 480.0, kd = 9.6;
  DataPtr d(mj_makeData(m.get()));
  const int key = KeyframeId(m.get(), "stand", "planner");
  mj_resetDataKeyframe(m.get(), d.get(), key);
  for (int i = 0; i < m->nu; ++i)
    EXPECT_EQ(d->ctrl[i], d->qpos[m->jnt_qposadr[m->actuator_trnid[2 * i]]]) << i;
  d->qpos[qadr] = -0.3;
  d->qvel[dof] = 0.5;
  d->ctrl[hip] = -0.1;
  mj_forward(m.get(), d.get());
  const double torque = d->actuator_force[hip] * m->actuator_gear[6 * hip];
  EXPECT_NEAR(torque, kp * (-0.1 + 0.3) - kd * 0.5, 1e-9);
  d->ctrl[hip] = 0.3;  // 0.6 rad: 288 N m asked, 120 N m the motor has
  mj_forward(m.get(), d.get());
  EXPECT_NEAR(d->actuator_force[hip] * m->actuator_gear[6 * hip], 120.0, 1e-9);
  EXPECT_EQ(m->actuator_ctrlrange[2 * hip], m->jnt_range[2 * joint]);
  const RobotDescription robot = RobotDescription::FromModel(m.get(), config.robot, "test");
  EXPECT_TRUE(robot.servo[hip]);
  EXPECT_NEAR(robot.kp[hip], kp, 1e-9);
  EXPECT_NEAR(robot.kd[hip], m->dof_damping[dof] + kd, 1e-9);
  const std::string e = ErrorOf([&] {
    LoadPlannerModel(LoadRunConfig(kConfigs + "humanoid_stand_pd.yaml",
                                   {"robot.motor_pd={kp: [1, 2], kd: [1, 2]}"}));
  });
  EXPECT_NE(e.find("robot.motor_pd.kp': has 2 entries; allowed 1 or 21"), std::string::npos) << e;
}

// The gain rules give each motor the gains its list would: kp = kp_per_gear x gear and kd =
// kd_per_kp x kp, bit for bit the model the per-actuator lists of the same values make (gears 20
// to 120, so kp 40 to 240 and kd 0.8 to 4.8). A rule beside its list, a kd list of the wrong
// length and a gain without the other are rejected by name.
TEST(HumanoidTest, MotorPdGainRulesMakeTheModelTheirListsMake) {
  const std::string file = kConfigs + "humanoid_stand_pd.yaml";
  ModelPtr by_rule =
      LoadPlannerModel(LoadRunConfig(file, {"robot.motor_pd={kp_per_gear: 2, kd_per_kp: 0.02}"}));
  ModelPtr plain(mj_loadXML("/usr/share/mujoco/model/humanoid/humanoid.xml", nullptr, nullptr, 0));
  ASSERT_TRUE(plain);
  std::string kp = "[", kd = "[";
  for (int i = 0; i < plain->nu; ++i) {
    const double g = plain->actuator_gear[6 * i];
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s%.17g", i ? ", " : "", 2 * g);
    kp += buf;
    std::snprintf(buf, sizeof buf, "%s%.17g", i ? ", " : "", 2 * g / 50);
    kd += buf;
  }
  ModelPtr by_list =
      LoadPlannerModel(LoadRunConfig(file, {"robot.motor_pd={kp: " + kp + "], kd: " + kd + "]}"}));
  ASSERT_EQ(by_rule->nu, 21);
  for (int i = 0; i < by_rule->nu; ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(by_rule->actuator_biasprm[i * mjNBIAS + k],
                by_list->actuator_biasprm[i * mjNBIAS + k])
          << i;
    }
    EXPECT_EQ(by_rule->actuator_gainprm[i * mjNGAIN], by_list->actuator_gainprm[i * mjNGAIN]) << i;
    EXPECT_EQ(by_rule->actuator_forcerange[2 * i + 1], by_list->actuator_forcerange[2 * i + 1])
        << i;
    EXPECT_EQ(by_rule->actuator_forcerange[2 * i + 1], 1.0) << i;  // gear x 1 N m at the joint
  }
  const RobotDescription robot =
      RobotDescription::FromModel(by_rule.get(), LoadRunConfig(file).robot, "test");
  const int knee = mj_name2id(by_rule.get(), mjOBJ_ACTUATOR, "left_knee");
  EXPECT_NEAR(robot.kp[knee], 160.0, 1e-12);  // the knee's gear is 80
  const auto error = [&](const std::string& set) {
    return ErrorOf([&] { LoadPlannerModel(LoadRunConfig(file, {set})); });
  };
  std::string e = error("robot.motor_pd.kp=[100]");
  EXPECT_NE(e.find("robot.motor_pd.kp_per_gear"), std::string::npos) << e;
  EXPECT_NE(e.find("only without a kp list"), std::string::npos) << e;
  e = error("robot.motor_pd={kp_per_gear: 2, kd: [1, 2]}");
  EXPECT_NE(e.find("robot.motor_pd.kd': has 2 entries; allowed 1 or 21"), std::string::npos) << e;
  e = error("robot.motor_pd={kp_per_gear: 2}");
  EXPECT_NE(e.find("robot.motor_pd.kd"), std::string::npos) << e;
  EXPECT_NE(e.find("is missing"), std::string::npos) << e;
}

}  // namespace
}  // namespace wbmppi
