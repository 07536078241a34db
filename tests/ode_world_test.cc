// The ODE plant against MuJoCo: passive dynamics, joint conventions, supported geometry.
#include "wbmppi/plant/ode_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "wbmppi/config/config_error.h"
#include "wbmppi/config/run_config.h"
#include "wbmppi/plant/mujoco_model.h"
#include "wbmppi/plant/simulated_plant.h"

namespace wbmppi {
namespace {

ModelPtr Plant(const std::string& scene) {
  return LoadModel(std::string(WBMPPI_SOURCE_DIR) + "/models/go1/" + scene + "_plant.xml", scene);
}

DataPtr Home(const mjModel* m) {
  DataPtr d(mj_makeData(m));
  mj_resetDataKeyframe(m, d.get(), KeyframeId(m, "home", "test"));
  mj_forward(m, d.get());
  return d;
}

TEST(OdeWorldTest, DroppedRobotSettlesToMujocosStandingHeight) {
  // Both engines: released 5 cm above the standing pose, PD holding the home joint targets.
  const ModelPtr m = Plant("flat");
  DataPtr mj = Home(m.get()), od = Home(m.get());
  for (mjData* d : {mj.get(), od.get()}) {
    d->qpos[2] += 0.05;
    mj_forward(m.get(), d);
  }
  OdeWorld ode(m.get(), od.get(), OdeConfig{});
  for (int k = 0; k < 750; ++k) {  // 1.5 s
    mj_step(m.get(), mj.get());
    ode.Step(m.get(), od.get());
  }
  // Settled: at rest, upright, standing on its feet (a fall would be 10+ cm lower).
  EXPECT_LT(std::abs(od->qvel[2]), 1e-2);
  EXPECT_GT(od->qpos[3], 0.999);
  EXPECT_GT(od->qpos[2], 0.2);
  EXPECT_NEAR(od->qpos[2], mj->qpos[2], 0.01) << "MuJoCo " << mj->qpos[2] << " m";
  EXPECT_GT(ode.contacts(), 3);  // four feet on the floor
}

TEST(OdeWorldTest, FreeFlightIsBallisticAndMatchesMujoco) {
  const ModelPtr m = Plant("flat");
  DataPtr mj = Home(m.get()), od = Home(m.get());
  for (mjData* d : {mj.get(), od.get()}) {
    d->qpos[2] = 2.0;  // far from the floor
    d->qvel[0] = 0.5;
    d->qvel[2] = 1.0;
    d->qvel[3] = 0.8;  // roll rate in the body frame
    mj_forward(m.get(), d);
  }
  OdeWorld ode(m.get(), od.get(), OdeConfig{});
  // Centre of mass of the whole robot: exactly ballistic in either engine.
  auto com = [&](const mjData* d) { return d->subtree_com[3 * 1 + 2]; };
  const double z0 = com(od.get());
  const int steps = 100;  // 0.2 s
  for (int k = 0; k < steps; ++k) {
    mj_step(m.get(), mj.get());
    ode.Step(m.get(), od.get());
  }
  const double t = steps * m->opt.timestep, g = -m->opt.gravity[2];
  const double ballistic = z0 + 1.0 * t - 0.5 * g * t * t;
  EXPECT_NEAR(com(od.get()), ballistic, 1e-3);
  EXPECT_NEAR(com(mj.get()), ballistic, 1e-3);
  EXPECT_NEAR(od->time, t, 1e-12);
  EXPECT_NEAR(od->qpos[0], mj->qpos[0], 2e-3);
  for (int i = 3; i < 7; ++i) EXPECT_NEAR(od->qpos[i], mj->qpos[i], 0.02) << "quat " << i;
  EXPECT_NEAR(od->qvel[3], mj->qvel[3], 0.05);
}

TEST(OdeWorldTest, JointAnglesKeepMujocosSignAndReference) {
  const ModelPtr m = Plant("flat");
  DataPtr d = Home(m.get());
  d->qpos[2] = 2.0;
  const int fr_thigh = 7 + 1, rl_hip = 7 + 9;
  d->qpos[fr_thigh] = 1.3;
  d->qpos[rl_hip] = -0.4;
  mj_forward(m.get(), d.get());
  for (int i = 0; i < m->nu; ++i) d->ctrl[i] = d->qpos[7 + i];  // hold the pose
  OdeWorld ode(m.get(), d.get(), OdeConfig{});
  ode.Step(m.get(), d.get());
  EXPECT_NEAR(d->qpos[fr_thigh], 1.3, 1e-3);
  EXPECT_NEAR(d->qpos[rl_hip], -0.4, 1e-3);
}

TEST(OdeWorldTest, HeightFieldsAreRejectedWithAClearMessage) {
  const ModelPtr m = Plant("rough");
  DataPtr d = Home(m.get());
  try {
    OdeWorld ode(m.get(), d.get(), OdeConfig{});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("height fields"), std::string::npos) << e.what();
  }
}

TEST(OdeWorldTest, PlantEngineIsAConfigField) {
  const std::string walk = std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml";
  EXPECT_EQ(LoadRunConfig(walk, {"plant.engine=ode"}).plant.engine, PlantEngine::kOde);
  EXPECT_THROW(LoadRunConfig(walk, {"plant.engine=bullet"}), ConfigError);
  EXPECT_THROW(LoadRunConfig(walk, {"plant.ode.substeps=0"}), ConfigError);
}

}  // namespace
}  // namespace wbmppi
