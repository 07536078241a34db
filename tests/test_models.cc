#include "test_models.h"

#include <unistd.h>

#include <cstdio>
#include <fstream>

namespace wbmppi::testing {

namespace {

// As the wbmppi command does at start: rollouts that diverge print nothing.
[[maybe_unused]] const bool kQuiet = (QuietMujocoWarnings(), true);

}  // namespace

ModelPtr FromString(const std::string& xml, const std::string& name) {
  const std::string path = "/tmp/wbmppi_test_" + name + "_" + std::to_string(getpid()) + ".xml";
  std::ofstream(path) << xml;
  ModelPtr m = LoadModel(path, name);
  std::remove(path.c_str());
  return m;
}

ModelPtr SliderModel() {
  return FromString(R"(
<mujoco>
  <option timestep="0.01"/>
  <worldbody>
    <body name="cart">
      <joint name="x" type="slide" axis="1 0 0" damping="2"/>
      <geom type="sphere" size="0.05" mass="1" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <actuator><position joint="x" kp="20" ctrlrange="-1 1" ctrllimited="true"/></actuator>
</mujoco>)",
                    "slider");
}

ModelPtr ExplodingModel() {
  return FromString(R"(
<mujoco>
  <option timestep="0.01"/>
  <worldbody>
    <body name="cart">
      <joint name="x" type="slide" axis="1 0 0"/>
      <geom type="sphere" size="0.05" mass="1" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <actuator><motor joint="x" gear="1e12" ctrlrange="-1 1" ctrllimited="true"/></actuator>
</mujoco>)",
                    "exploding");
}

ModelPtr Go1PlannerModel() {
  return LoadModel(std::string(WBMPPI_SOURCE_DIR) + "/models/go1/flat_planner.xml", "planner");
}

Go1Fixture::Go1Fixture() {
  GoalPhase walk;
  walk.position = {1.0, 0.0, 0.27};
  walk.gait = GaitKind::kTrot;
  walk.speed = 0.4;
  task_config.goals = {walk};
  DataPtr d(mj_makeData(model.get()));
  mj_resetDataKeyframe(model.get(), d.get(), 0);
  qpos.assign(d->qpos, d->qpos + model->nq);
  qvel.assign(model->nv, 0.0);
  qvel[0] = 0.1;
}

double SliderConstantCost(const mjModel* m, double u, double target, int steps) {
  DataPtr d(mj_makeData(m));
  double cost = 0;
  for (int k = 0; k < steps; ++k) {
    d->ctrl[0] = u;
    mj_step(m, d.get());
    cost += (d->qpos[0] - target) * (d->qpos[0] - target);
  }
  return cost;
}

}  // namespace wbmppi::testing
