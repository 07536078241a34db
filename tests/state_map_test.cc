// The plant-to-planner state map: same-named joints copied, a free body projected onto a planar
// body's slides and vertical hinge (checked through MuJoCo's own kinematics of both models), the
// identity for equal layouts, and precise errors.
#include "wbmppi/plant/state_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "alloc_counter.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/plant/mujoco_model.h"

namespace wbmppi {
namespace {

ModelPtr FromXml(const std::string& xml) {
  char error[512] = "";
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  mj_makeEmptyFileVFS(&vfs, "m.xml", static_cast<int>(xml.size()));
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs.filedata[vfs.nfile - 1]));
  mjModel* m = mj_loadXML("m.xml", &vfs, error, sizeof(error));
  mj_deleteVFS(&vfs);
  EXPECT_NE(m, nullptr) << error;
  return ModelPtr(m);
}

// A free box and a swinging arm, with one motor.
const char* kFree = R"(<mujoco><worldbody>
  <body name="box" pos="0 0 0.5"><freejoint name="box"/><geom type="box" size="0.2 0.1 0.1"/></body>
  <body name="arm" pos="0 1 1"><joint name="swing" axis="0 1 0"/><geom type="capsule" fromto="0 0 0 0 0 -0.5" size="0.05"/></body>
</worldbody><actuator><motor joint="swing"/></actuator></mujoco>)";

// The same world with the arm first and the box planar: slides along x and y (x with a
// reference), then a hinge about -z, its origin off the world's.
const char* kPlanar = R"(<mujoco><worldbody>
  <body name="arm" pos="0 1 1"><joint name="swing" axis="0 1 0"/><geom type="capsule" fromto="0 0 0 0 0 -0.5" size="0.05"/></body>
  <body name="box" pos="0.1 -0.2 0.5">
    <joint name="box_x" type="slide" axis="1 0 0" ref="0.25"/>
    <joint name="box_y" type="slide" axis="0 1 0"/>
    <joint name="box_yaw" type="hinge" axis="0 0 -1"/>
    <geom type="box" size="0.2 0.1 0.1"/></body>
</worldbody><actuator><motor joint="swing"/></actuator></mujoco>)";

double Yaw(const double* xmat) { return std::atan2(xmat[3], xmat[0]); }  // R(1,0), R(0,0)

TEST(StateMapTest, ProjectsAFreeBodyOntoPlanarJointsAsMujocoSeesThem) {
  ModelPtr from = FromXml(kFree), to = FromXml(kPlanar);
  const StateMap map(from.get(), to.get());
  EXPECT_FALSE(map.identity());
  ASSERT_EQ(map.nq(), 4);
  ASSERT_EQ(map.nv(), 4);
  // A tilted, turned, moving box and a swinging arm.
  DataPtr a(mj_makeData(from.get()));
  const double pos[3] = {1.3, -0.7, 0.52};
  double yaw_quat[4], tilt[4], quat[4];
  const double z[3] = {0, 0, 1}, x[3] = {1, 0, 0};
  mju_axisAngle2Quat(yaw_quat, z, 0.8);
  mju_axisAngle2Quat(tilt, x, 0.05);
  mju_mulQuat(quat, yaw_quat, tilt);
  mju_copy3(a->qpos, pos);
  mju_copy4(a->qpos + 3, quat);
  a->qpos[7] = 0.3;
  const double v[3] = {0.4, -0.3, 0.1}, omega_world[3] = {0.1, 0.2, 1.5};
  mju_copy3(a->qvel, v);
  mju_negQuat(yaw_quat, quat);
  mju_rotVecQuat(a->qvel + 3, omega_world, yaw_quat);  // free joints take body-frame rates
  a->qvel[6] = -2.0;
  DataPtr b(mj_makeData(to.get()));
  map.Map(a->qpos, a->qvel, b->qpos, b->qvel);
  EXPECT_EQ(b->qpos[0], 0.3);  // the arm, copied by name
  EXPECT_EQ(b->qvel[0], -2.0);
  // The planar box where the free one is, seen from above, by MuJoCo's kinematics of both.
  mj_forward(from.get(), a.get());
  mj_forward(to.get(), b.get());
  const int ba = mj_name2id(from.get(), mjOBJ_BODY, "box");
  const int bb = mj_name2id(to.get(), mjOBJ_BODY, "box");
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(b->xpos[3 * bb + i], a->xpos[3 * ba + i], 1e-12);
  EXPECT_NEAR(b->xpos[3 * bb + 2], 0.5, 1e-12);  // its own height
  EXPECT_NEAR(Yaw(b->xmat + 9 * bb), Yaw(a->xmat + 9 * ba), 1e-12);
  EXPECT_NEAR(Yaw(b->xmat + 9 * bb), 0.8, 1e-12);
  // Velocities: the world-frame x, y and yaw rate of the box's origin (mj_objectVelocity: angular
  // then linear).
  double va[6], vb[6];
  mj_objectVelocity(from.get(), a.get(), mjOBJ_BODY, ba, va, 0);
  mj_objectVelocity(to.get(), b.get(), mjOBJ_BODY, bb, vb, 0);
  EXPECT_NEAR(vb[3], va[3], 1e-12);
  EXPECT_NEAR(vb[4], va[4], 1e-12);
  EXPECT_NEAR(vb[2], va[2], 1e-12);
  EXPECT_NEAR(vb[2], 1.5, 1e-12);
  EXPECT_NEAR(b->qpos[1], 1.3 - 0.1 + 0.25, 1e-12);  // the reference counts: qpos = ref at pos
  // The loops map every state they hand the planner: allocation-free.
  MappedState mapped(map);
  testing::AllocationCounter counter;
  for (int i = 0; i < 10; ++i) mapped.Set(a->qpos, a->qvel);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(mapped.qpos()[1], b->qpos[1]);
}

TEST(StateMapTest, EqualLayoutsAreTheIdentity) {
  ModelPtr from = FromXml(kFree), to = FromXml(kFree);
  const StateMap map(from.get(), to.get());
  EXPECT_TRUE(map.identity());
  const std::vector<double> q = {1, 2, 3, 1, 0, 0, 0, 0.5}, v = {1, 2, 3, 4, 5, 6, 7};
  std::vector<double> q2(8), v2(7);
  map.Map(q.data(), v.data(), q2.data(), v2.data());
  EXPECT_EQ(q2, q);
  EXPECT_EQ(v2, v);
  MappedState mapped(map);
  mapped.Set(q.data(), v.data());
  EXPECT_EQ(mapped.qpos(), q.data());  // no copy at all
}

std::string MapError(const std::string& to_xml, const char* from_xml = kFree) {
  ModelPtr from = FromXml(from_xml), to = FromXml(to_xml);
  try {
    StateMap map(from.get(), to.get());
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(StateMapTest, NamesTheJointThatHasNoCounterpart) {
  std::string planar = kPlanar;
  // A joint on a body the plant does not have.
  std::string lid = planar;
  lid.replace(lid.find("</worldbody>"), 0,
              R"(<body name="lid" pos="3 0 0"><joint name="lid_hinge"/><geom size="0.1"/></body>)");
  const std::string e1 = MapError(lid);
  EXPECT_NE(e1.find("'lid_hinge'"), std::string::npos) << e1;
  EXPECT_NE(e1.find("not a free body"), std::string::npos) << e1;
  // A planar hinge that is not vertical.
  std::string tilted = planar;
  tilted.replace(tilted.find("axis=\"0 0 -1\""), 13, "axis=\"1 0 1\"");
  const std::string e2 = MapError(tilted);
  EXPECT_NE(e2.find("'box_yaw'"), std::string::npos) << e2;
  EXPECT_NE(e2.find("not vertical"), std::string::npos) << e2;
  // Different actuators.
  std::string no_motor = planar;
  no_motor.replace(no_motor.find("<actuator>"),
                   no_motor.find("</actuator>") + 11 - no_motor.find("<actuator>"), "");
  const std::string e3 = MapError(no_motor);
  EXPECT_NE(e3.find("actuators"), std::string::npos) << e3;
}

}  // namespace
}  // namespace wbmppi
