// plant.perturb: each perturbation changes the plant as stated, against oracles that do not
// reuse the implementation (MuJoCo's own mass matrix and contact list, a sliding box's stopping
// distance, the log's columns), and the delays shift by exactly their number of steps.
#include "wbmppi/plant/perturbation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "wbmppi/config/config_error.h"
#include "wbmppi/config/run_config.h"
#include "wbmppi/eval/run_log.h"
#include "wbmppi/loop/observation_delay.h"
#include "wbmppi/loop/sync_runner.h"
#include "wbmppi/plant/simulated_plant.h"

namespace wbmppi {
namespace {

const std::string kDir = std::string(WBMPPI_SOURCE_DIR) + "/configs/";

// Plant data at the keyframe after mj_forward (a copy the test may change).
DataPtr ForwardCopy(const SimulatedPlant& p) {
  DataPtr d(mj_makeData(p.model()));
  mj_copyData(d.get(), p.model(), p.data());
  mj_forward(p.model(), d.get());
  return d;
}

TEST(PerturbationTest, PayloadAddsItsMassAndItsInertiaAboutTheRootJoint) {
  const SimulatedPlant nominal(PlantSetupOf(LoadRunConfig(kDir + "walk.yaml")));
  const double m = 1.5, p[3] = {0.1, -0.03, 0.05};
  const SimulatedPlant loaded(PlantSetupOf(LoadRunConfig(
      kDir + "walk.yaml",
      {"plant.perturb.payload_kg=1.5", "plant.perturb.payload_offset=[0.1, -0.03, 0.05]"})));
  const mjModel* a = nominal.model();
  const mjModel* b = loaded.model();
  EXPECT_NEAR(mj_getTotalmass(b) - mj_getTotalmass(a), m, 1e-12);
  // The joint-space inertia of the free root joint (MuJoCo's composite rigid body algorithm): the
  // point mass adds m to the translational block and m (|p|^2 I - p p') to the rotational block
  // (angular velocity in the root frame, about the root's origin).
  DataPtr da = ForwardCopy(nominal), db = ForwardCopy(loaded);
  std::vector<double> Ma(a->nv * a->nv), Mb(b->nv * b->nv);
  mj_fullM(a, Ma.data(), da->qM);
  mj_fullM(b, Mb.data(), db->qM);
  const int nv = a->nv;
  const double pp = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(Mb[i * nv + j] - Ma[i * nv + j], i == j ? m : 0.0, 1e-9) << i << j;
      const double rot = m * ((i == j ? pp : 0.0) - p[i] * p[j]);
      EXPECT_NEAR(Mb[(3 + i) * nv + 3 + j] - Ma[(3 + i) * nv + 3 + j], rot, 1e-9) << i << j;
    }
  // And the whole robot's centre of mass moves to the mass-weighted mean.
  const double M = mj_getTotalmass(a);
  const int root = nominal.robot().root_body;
  double pw[3];
  mju_rotVecMat(pw, p, da->xmat + 9 * root);
  for (int i = 0; i < 3; ++i) {
    const double expect =
        (M * da->subtree_com[3 * root + i] + m * (da->xpos[3 * root + i] + pw[i])) / (M + m);
    EXPECT_NEAR(db->subtree_com[3 * root + i], expect, 1e-12) << i;
  }
}

TEST(PerturbationTest, GainAndForceLimitScalesChangeTheServoForce) {
  const SimulatedPlant nominal(PlantSetupOf(LoadRunConfig(kDir + "walk.yaml")));
  const SimulatedPlant weak(PlantSetupOf(LoadRunConfig(
      kDir + "walk.yaml", {"plant.perturb.kp_scale=0.85", "plant.perturb.force_limit_scale=0.5"})));
  DataPtr da = ForwardCopy(nominal), db = ForwardCopy(weak);
  const mjModel* m = nominal.model();
  for (int i = 0; i < m->nu; ++i) {  // a small error: force kp e, 85 % of it
    const double q = da->qpos[m->jnt_qposadr[m->actuator_trnid[2 * i]]];
    da->ctrl[i] = db->ctrl[i] = q + 0.05;
  }
  mj_forward(m, da.get());
  mj_forward(weak.model(), db.get());
  for (int i = 0; i < m->nu; ++i)
    EXPECT_NEAR(db->actuator_force[i], 0.85 * da->actuator_force[i], 1e-9);
  for (int i = 0; i < m->nu; ++i) {  // a large error: the force saturates at half the limit
    const double q = da->qpos[m->jnt_qposadr[m->actuator_trnid[2 * i]]];
    db->ctrl[i] = q + 3.0;
    ASSERT_TRUE(m->actuator_forcelimited[i]);
  }
  mj_forward(weak.model(), db.get());
  for (int i = 0; i < m->nu; ++i)
    EXPECT_NEAR(db->actuator_force[i], 0.5 * m->actuator_forcerange[2 * i + 1], 1e-9) << i;
}

TEST(PerturbationTest, FloorFrictionIsTheFrictionOfEveryGroundContact) {
  // The feet's own friction is 0.8: without priority MuJoCo would keep 0.8 for a floor of 0.4.
  const SimulatedPlant p(
      PlantSetupOf(LoadRunConfig(kDir + "walk.yaml", {"plant.perturb.floor_friction=0.4"})));
  DataPtr d = ForwardCopy(p);
  const int floor = mj_name2id(p.model(), mjOBJ_GEOM, "floor");
  int n = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.geom1 != floor && c.geom2 != floor) continue;
    EXPECT_DOUBLE_EQ(c.friction[0], 0.4);
    ++n;
  }
  EXPECT_GE(n, 4);  // the four feet stand on it
}

// Distance a free box slides from 1 m/s on the box_push floor (the robot stands still, far away).
double SlidingDistance(const std::vector<std::string>& sets) {
  const SimulatedPlant p(PlantSetupOf(LoadRunConfig(kDir + "box_push_forward.yaml", sets)));
  const mjModel* m = p.model();
  DataPtr d = ForwardCopy(p);
  const int box = p.robot().object_qpos,
            dof = m->jnt_dofadr[m->body_jntadr[mj_name2id(m, mjOBJ_BODY, kSceneBoxName)]];
  const double x0 = d->qpos[box];
  d->qvel[dof] = 1.0;
  for (int k = 0; k < 1000; ++k) mj_step(m, d.get());  // 2 s: it stops within 0.3 s
  EXPECT_LT(std::abs(d->qvel[dof]), 1e-3);
  return d->qpos[box] - x0;
}

TEST(PerturbationTest, FloorFrictionSetsHowFarAPushedBoxSlides) {
  // Coulomb sliding from v: d = v^2 / (2 mu g). MuJoCo's soft contact stops it within 3 %
  // (measured: 0.6 % and 0.9 %).
  const double g = 9.81;
  const double at04 = SlidingDistance({"plant.perturb.floor_friction=0.4"});
  const double at08 = SlidingDistance({"plant.perturb.floor_friction=0.8"});
  EXPECT_NEAR(at04, 1 / (2 * 0.4 * g), 0.03 / (2 * 0.4 * g));
  EXPECT_NEAR(at08, 1 / (2 * 0.8 * g), 0.03 / (2 * 0.8 * g));
  EXPECT_GT(at04, 1.8 * at08) << at04 << " " << at08;  // less friction, farther
}

TEST(PerturbationTest, ObjectFrictionIsTheFrictionOfEveryContactWithTheBox) {
  // The box resting on the root: root geoms have 0.6, the box 0.1 (scene.box.robot_friction),
  // MuJoCo's rule would give 0.6, the perturbation makes it 0.3.
  const SimulatedPlant p(PlantSetupOf(
      LoadRunConfig(kDir + "box_push_forward.yaml", {"plant.perturb.object_friction=0.3"})));
  DataPtr d = ForwardCopy(p);
  const mjModel* m = p.model();
  const int root = p.robot().root_body, q = p.robot().object_qpos;
  d->qpos[q] = d->xpos[3 * root];
  d->qpos[q + 1] = d->xpos[3 * root + 1];
  d->qpos[q + 2] = d->xpos[3 * root + 2] + 0.2;  // 0.18 m half size: it overlaps the root's top
  mj_forward(m, d.get());
  const int box = mj_name2id(m, mjOBJ_BODY, kSceneBoxName);
  int n = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (m->geom_bodyid[c.geom1] != box && m->geom_bodyid[c.geom2] != box) continue;
    EXPECT_DOUBLE_EQ(c.friction[0], 0.3);
    ++n;
  }
  EXPECT_GE(n, 1);
}

TEST(PerturbationTest, ActuationDelayShiftsTheAppliedCtrlInTheLogByExactlyTheDelay) {
  // 20 ms = 10 plant steps = 2 control periods: row i applies row i-2's command; the first two
  // rows apply the keyframe's ctrl.
  const RunConfig config = LoadRunConfig(
      kDir + "walk.yaml", {"plant.perturb.actuation_delay_s=0.02", "run.duration_s=0.3"});
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("wbmppi_delay_" + std::to_string(::getpid()) + ".csv");
  SyncRunner runner(config);
  {
    RunLog log(path.string(), runner.plant_model(), false, true);
    runner.Run(&log);
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) header.push_back(line);
  const int nu = runner.plant_model()->nu;
  int u0 = -1, a0 = -1;
  for (int i = 0; i < static_cast<int>(header.size()); ++i) {
    if (u0 < 0 && header[i].rfind("u_", 0) == 0) u0 = i;
    if (a0 < 0 && header[i].rfind("applied_", 0) == 0) a0 = i;
  }
  ASSERT_GE(u0, 0);
  ASSERT_EQ(a0, static_cast<int>(header.size()) - nu);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    rows.emplace_back();
    for (std::stringstream ss(line); std::getline(ss, line, ',');) rows.back().push_back(line);
  }
  std::filesystem::remove(path);
  ASSERT_EQ(rows.size(), 30u);
  const mjModel* m = runner.plant_model();
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < nu; ++j)
      EXPECT_NEAR(std::stod(rows[i][a0 + j]), m->key_ctrl[j], 1e-6) << i << " " << j;
  int differ = 0;
  for (std::size_t i = 2; i < rows.size(); ++i)
    for (int j = 0; j < nu; ++j) {
      EXPECT_EQ(rows[i][a0 + j], rows[i - 2][u0 + j]) << i << " " << j;
      differ += rows[i][a0 + j] != rows[i][u0 + j];
    }
  EXPECT_GT(differ, 100);  // the plan does change from step to step: the shift is visible
}

TEST(PerturbationTest, ObservationDelayReturnsTheStateFromExactlyThatManyStepsAgo) {
  const double q0[2] = {0, 0}, v0[1] = {0};
  ObservationDelay delay(3, 2, 1, q0, v0);
  for (int k = 1; k <= 10; ++k) {
    const double q[2] = {1.0 * k, -1.0 * k}, v[1] = {10.0 * k};
    delay.Push(q, v);
    const double expect = k >= 3 ? k - 3 : 0;
    EXPECT_EQ(delay.qpos()[0], expect);
    EXPECT_EQ(delay.qpos()[1], -expect);
    EXPECT_EQ(delay.qvel()[0], 10 * expect);
  }
  ObservationDelay none(0, 2, 1, q0, v0);
  const double q[2] = {5, 6}, v[1] = {7};
  none.Push(q, v);
  EXPECT_EQ(none.qpos()[1], 6);
  EXPECT_EQ(none.qvel()[0], 7);
}

TEST(PerturbationTest, BadValuesAreRejectedWithTheFieldAndItsRange) {
  auto message = [](const std::string& cfg, const std::string& set) {
    try {
      SimulatedPlant p(PlantSetupOf(LoadRunConfig(kDir + cfg, {set})));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("walk.yaml", "plant.perturb.payload_kg=-1").find("plant.perturb.payload_kg"),
            std::string::npos);
  EXPECT_NE(message("walk.yaml", "plant.perturb.kp_scale=0").find("[0.1, 5]"), std::string::npos)
      << message("walk.yaml", "plant.perturb.kp_scale=0");
  EXPECT_NE(message("walk.yaml", "plant.perturb.actuation_delay_s=0.003")
                .find("whole number of plant steps"),
            std::string::npos);
  EXPECT_NE(message("walk.yaml", "plant.perturb.object_friction=0.3").find("no body 'box'"),
            std::string::npos);
}

}  // namespace
}  // namespace wbmppi
