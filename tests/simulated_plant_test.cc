// The plant's PD path used by the robot bridge: same physics as the plan path for the same gains.
#include "wbmppi/plant/simulated_plant.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "wbmppi/config/config_error.h"
#include "wbmppi/config/run_config.h"
#include "wbmppi/eval/run_log.h"
#include "wbmppi/loop/sync_runner.h"
#include "wbmppi/planner/interpolation.h"
#include "wbmppi/robot/robot_description.h"
#include "wbmppi/safety/pd_command.h"
#include "wbmppi/safety/torque_limit.h"

namespace wbmppi {
namespace {

namespace fs = std::filesystem;

const std::string kWalk = std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml";

TEST(SimulatedPlantTest, ReportsItsOwnMujocoWarnings) {
  // The planner no longer silences MuJoCo's warnings process-wide: the plant counts its own from
  // mjData::warning, whatever handler the program installed.
  const RunConfig config = LoadRunConfig(kWalk);
  SimulatedPlant p(PlantSetupOf(config));
  const SplineBasis basis(Interpolation::kZero, {0.0});
  Plan plan(basis, p.model()->nu);
  std::copy(p.data()->ctrl, p.data()->ctrl + p.model()->nu, plan.knot_values());
  for (int k = 0; k < 10; ++k) p.Step(plan);
  EXPECT_EQ(p.warnings(), 0);
  const_cast<mjData*>(p.data())->qvel[0] = std::nan("");  // MuJoCo resets and warns: bad QVEL
  p.Step(plan);
  EXPECT_EQ(p.warnings(), 1);
  EXPECT_NE(p.first_warning().find("QVEL"), std::string::npos) << p.first_warning();
}

TEST(SimulatedPlantTest, PdStepWithTheModelGainsEqualsThePlanStep) {
  const RunConfig config = LoadRunConfig(kWalk);
  SimulatedPlant a(PlantSetupOf(config)), b(PlantSetupOf(config));
  const SplineBasis basis(Interpolation::kZero, {0.0, 0.13, 0.26, 0.39});
  Plan plan(basis, 12);
  std::vector<double> u(a.data()->ctrl, a.data()->ctrl + 12);
  u[1] += 0.2;  // a thigh target away from the pose: the servo works
  for (int j = 0; j < 4; ++j) std::copy(u.begin(), u.end(), plan.knot_values() + 12 * j);
  PdCommand c;
  std::copy(u.begin(), u.end(), c.q_des.begin());
  c.kp.fill(55);  // go1.xml: position servos kp 55, joint damping 3
  c.kd.fill(3);
  for (int k = 0; k < 200; ++k) {
    a.Step(plan);
    b.StepPd(c);
  }
  for (int i = 0; i < a.model()->nq; ++i) EXPECT_EQ(a.data()->qpos[i], b.data()->qpos[i]) << i;
}

TEST(SimulatedPlantTest, PdStepWithTheModelGainsEqualsThePlanStepForGearedTorqueMotors) {
  // MuJoCo's humanoid behind robot.motor_pd: torque motors with gears 20..120 made PD servos. The
  // bridge's robot applies a PdCommand with the model's own gains (RobotDescription); that must be
  // the servo the planner planned with, and its torque estimate the joint torque.
  const RunConfig config =
      LoadRunConfig(std::string(WBMPPI_SOURCE_DIR) + "/configs/humanoid_stand_pd.yaml");
  SimulatedPlant a(PlantSetupOf(config)), b(PlantSetupOf(config));
  const mjModel* m = a.model();
  const RobotDescription robot = RobotDescription::FromModel(m, config.robot, "test");
  ASSERT_GT(m->actuator_gear[6 * 6], 1.0);  // the right knee: a geared motor
  const SplineBasis basis(Interpolation::kZero, {0.0, 0.13, 0.26, 0.39});
  Plan plan(basis, m->nu);
  std::vector<double> u(a.data()->ctrl, a.data()->ctrl + m->nu);
  for (int i = 0; i < m->nu; ++i)
    u[i] = std::clamp(0.1, m->actuator_ctrlrange[2 * i], m->actuator_ctrlrange[2 * i + 1]);
  for (int j = 0; j < 4; ++j) std::copy(u.begin(), u.end(), plan.knot_values() + m->nu * j);
  PdCommand c;
  std::copy(u.begin(), u.end(), c.q_des.begin());
  std::copy(robot.kp.begin(), robot.kp.end(), c.kp.begin());
  std::copy(robot.kd.begin(), robot.kd.end(), c.kd.begin());
  for (int k = 0; k < 100; ++k) {
    a.Step(plan);
    b.StepPd(c);
  }
  for (int i = 0; i < m->nq; ++i) EXPECT_NEAR(a.data()->qpos[i], b.data()->qpos[i], 1e-6) << i;
  // The safety layer's torque limit is the motor's: gear x its unit control range.
  const TorqueLimit limit = TorqueLimit::FromModel(m, 1.0, 0.0);
  EXPECT_DOUBLE_EQ(limit.Bound(6, 1.0, 0.0), m->actuator_gear[6 * 6]);
  // The joint torque of the last step, as the PD law gives it at that step's start state.
  for (int i : {0, 6, 12}) {
    const int dof = m->jnt_dofadr[m->actuator_trnid[2 * i]];
    const double gear = m->actuator_gear[6 * i];
    EXPECT_NEAR(b.JointTorque(i), gear * a.data()->actuator_force[i] + a.data()->qfrc_passive[dof],
                1e-6 * gear)
        << i;
  }
}

TEST(SimulatedPlantTest, DampingCommandAppliesNoServoTorque) {
  const RunConfig config = LoadRunConfig(kWalk);
  SimulatedPlant p(PlantSetupOf(config));
  p.StepPd(DampingCommand(3.0));  // the legs start to fold: joint velocities
  const int dof = p.model()->jnt_dofadr[p.model()->actuator_trnid[2 * 2]];
  const double qd = p.data()->qvel[dof];
  ASSERT_NE(qd, 0.0);
  p.StepPd(DampingCommand(3.0));
  for (int i = 0; i < 12; ++i) EXPECT_EQ(p.data()->actuator_force[i], 0.0) << i;
  // The torque of that step (forces are computed at its start state) is only the damping.
  EXPECT_NEAR(p.JointTorque(2), -3.0 * qd, 1e-9);
}

TEST(SimulatedPlantTest, OneMjcfWithPhysicsOverridesRunsExactlyTheTwoFileModels) {
  // configs/walk_one_model.yaml: models/go1/flat.xml (no <option>) for both models, physics from
  // model.planner_solver / model.plant_solver. Same options, same plant trajectory and the same
  // plans as configs/walk.yaml's two files.
  const RunConfig two = LoadRunConfig(kWalk, {"run.duration_s=0.3"});
  const RunConfig one = LoadRunConfig(
      std::string(WBMPPI_SOURCE_DIR) + "/configs/walk_one_model.yaml", {"run.duration_s=0.3"});
  EXPECT_EQ(one.model.planner, one.model.plant);
  SyncRunner a(two), b(one);
  const mjOption& pa = a.plant_model()->opt;
  const mjOption& pb = b.plant_model()->opt;
  EXPECT_EQ(pa.timestep, pb.timestep);
  EXPECT_EQ(pa.cone, pb.cone);
  EXPECT_EQ(pa.impratio, pb.impratio);
  EXPECT_EQ(pa.solver, pb.solver);
  EXPECT_EQ(pa.iterations, pb.iterations);
  EXPECT_EQ(pa.tolerance, pb.tolerance);
  const fs::path dir = fs::temp_directory_path() / ("wbmppi_one_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    RunLog la((dir / "a.csv").string(), a.plant_model()),
        lb((dir / "b.csv").string(), b.plant_model());
    a.Run(&la);
    b.Run(&lb);
  }
  std::ifstream fa(dir / "a.csv"), fb(dir / "b.csv");
  std::string x, y;
  std::getline(fa, x);
  std::getline(fb, y);
  EXPECT_EQ(x, y);
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    return cells;
  };
  const std::vector<std::string> header = split(x);
  const auto skip = std::find(header.begin(), header.end(), "planning_ms") - header.begin();
  ASSERT_LT(skip, static_cast<long>(header.size()));
  int rows = 0;
  while (std::getline(fa, x) && std::getline(fb, y)) {  // all but the wall-clock planning_ms
    std::vector<std::string> cx = split(x), cy = split(y);
    cx.erase(cx.begin() + skip);
    cy.erase(cy.begin() + skip);
    EXPECT_EQ(cx, cy) << "row " << rows;
    ++rows;
  }
  EXPECT_EQ(rows, 30);
  fs::remove_all(dir);
}

TEST(SimulatedPlantTest, SolverOverridesSetTheOptionsAndTheDisableFlags) {
  const std::string path = std::string(WBMPPI_SOURCE_DIR) + "/models/go1/flat_planner.xml";
  ModelPtr keep = LoadModel(path, "planner"), trade = LoadModel(path, "planner");
  ApplySolver(keep.get(), SolverConfig{});
  SolverConfig s;
  s.solver = SolverOption::kCg;
  s.iterations = 4;
  s.frictionloss = false;
  s.warmstart = false;
  ApplySolver(trade.get(), s);
  EXPECT_EQ(keep->opt.solver, mjSOL_NEWTON);  // the model file's
  EXPECT_EQ(keep->opt.disableflags, 0);
  EXPECT_EQ(trade->opt.solver, mjSOL_CG);
  EXPECT_EQ(trade->opt.iterations, 4);
  EXPECT_EQ(trade->opt.disableflags, mjDSBL_WARMSTART);
  for (int i = 0; i < keep->nv; ++i) {  // frictionloss false zeroes the joints' dry friction
    EXPECT_EQ(trade->dof_frictionloss[i], 0) << "dof " << i;
    if (i >= 6) {
      EXPECT_GT(keep->dof_frictionloss[i], 0) << "dof " << i;  // the model file's
    }
  }
  EXPECT_EQ(keep->opt.jacobian, mjJAC_AUTO);  // the model file's (MuJoCo's default)
  EXPECT_EQ(trade->opt.jacobian, mjJAC_AUTO);
  // Without the warm start, a standing robot's solve starts from scratch every step: the same
  // state gives different contact forces after 4 CG iterations than with it.
  ModelPtr warm = LoadModel(path, "planner");
  s.warmstart = true;
  ApplySolver(warm.get(), s);
  DataPtr a(mj_makeData(warm.get())), b(mj_makeData(trade.get()));
  for (auto [m, d] : {std::pair{warm.get(), a.get()}, std::pair{trade.get(), b.get()}}) {
    mj_resetDataKeyframe(m, d, 0);
    for (int k = 0; k < 50; ++k) mj_step(m, d);
  }
  double diff = 0;
  for (int i = 0; i < warm->nv; ++i) diff += std::abs(a->qacc[i] - b->qacc[i]);
  EXPECT_GT(diff, 0.0);
}

TEST(SimulatedPlantTest, SparseAndDenseJacobiansSimulateTheSameMotion) {
  // The layout changes only the order of the arithmetic: the robot and box of the push scene,
  // dropped from their keyframe and stepped 1 s on the planner's 4-iteration Newton solve, end
  // in the same state to far below anything the task can see (1e-9 m, 1e-9 rad).
  const std::string path = std::string(WBMPPI_SOURCE_DIR) + "/models/go1/box_push_planner.xml";
  ModelPtr dense = LoadModel(path, "planner"), sparse = LoadModel(path, "planner");
  SolverConfig s;
  s.jacobian = JacobianOption::kDense;
  ApplySolver(dense.get(), s);
  s.jacobian = JacobianOption::kSparse;
  ApplySolver(sparse.get(), s);
  ASSERT_EQ(dense->opt.jacobian, mjJAC_DENSE);
  ASSERT_EQ(sparse->opt.jacobian, mjJAC_SPARSE);
  DataPtr a(mj_makeData(dense.get())), b(mj_makeData(sparse.get()));
  for (auto [m, d] : {std::pair{dense.get(), a.get()}, std::pair{sparse.get(), b.get()}}) {
    mj_resetDataKeyframe(m, d, 0);
    d->qpos[2] += 0.05;  // a drop onto the feet: contacts open and close
    for (int k = 0; k < 100; ++k) mj_step(m, d);
    EXPECT_GT(d->ncon, 4) << "feet and the box on the floor";
  }
  double diff = 0;
  for (int i = 0; i < dense->nq; ++i) diff = std::max(diff, std::abs(a->qpos[i] - b->qpos[i]));
  EXPECT_LT(diff, 1e-9);
}

TEST(SimulatedPlantTest, WrongNamesAreRejectedNamingModelFileFieldAndWhatTheModelHas) {
  auto message = [](const std::string& set) {
    try {
      SimulatedPlant p(PlantSetupOf(LoadRunConfig(kWalk, {set})));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string root = message("robot.root_body=torso");
  EXPECT_NE(root.find("flat_plant.xml"), std::string::npos) << root;
  EXPECT_NE(root.find("robot.root_body"), std::string::npos) << root;
  EXPECT_NE(root.find("free bodies: trunk"), std::string::npos) << root;
  const std::string feet = message("robot.feet=[FR_foot, FL_foot, RR_foot, RL_fot]");
  EXPECT_NE(feet.find("robot.feet"), std::string::npos) << feet;
  EXPECT_NE(feet.find("RL_foot"), std::string::npos) << feet;  // what the model does have
  const std::string key = message("model.keyframe=crouch");
  EXPECT_NE(key.find("model.keyframe"), std::string::npos) << key;
  EXPECT_NE(key.find("keyframes: home"), std::string::npos) << key;
}

}  // namespace
}  // namespace wbmppi
