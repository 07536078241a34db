// The ROS 1 transport's setup checks: a config or model it cannot use is a ConfigError naming the
// field, raised before any ROS node or master is involved (no master runs in this test).
#include "wbmppi/bridge/ros1_transport.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "test_models.h"
#include "wbmppi/config/config_error.h"

namespace wbmppi {
namespace {

// The message of the ConfigError that making a controller (or robot) end throws, or "".
std::string Error(const BridgeConfig& c, const mjModel* m, bool robot = false) {
  try {
    if (robot)
      MakeRos1RobotTransport(c, m);
    else
      MakeRos1ControllerTransport(c, m);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

BridgeConfig Ros1() {
  BridgeConfig c;
  c.transport = TransportKind::kRos1;
  c.ros1.master_timeout_s = 0.1;
  return c;
}

TEST(Ros1TransportConfig, BadTopicsAndSlotMapsAreConfigErrorsNamingTheField) {
  if (!HaveRos1()) GTEST_SKIP() << "built without ROS 1";
  ModelPtr m = testing::Go1PlannerModel();
  BridgeConfig c = Ros1();
  c.ros1.low_cmd_topic = "bad name";
  EXPECT_NE(Error(c, m.get()).find("field 'bridge.ros1.low_cmd_topic'"), std::string::npos);
  c = Ros1();
  c.ros1.samples_topic = "";
  EXPECT_NE(Error(c, m.get(), true).find("bridge.ros1.samples_topic"), std::string::npos);
  c = Ros1();
  c.ros1.motor_slots = {0, 1, 2};
  EXPECT_NE(Error(c, m.get()).find("field 'bridge.ros1.motor_slots': 3 entries"),
            std::string::npos);
  c.ros1.motor_slots = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 11};
  EXPECT_NE(Error(c, m.get(), true).find("slot 11 is used twice"), std::string::npos);
  c = Ros1();
  c.ros1.controller_node = "a/b";
  EXPECT_NE(Error(c, m.get()).find("node name 'a/b'"), std::string::npos);
}

// A floating body with `n` hinge joints, each driven by a position servo.
ModelPtr ChainModel(int n) {
  std::string xml = "<mujoco><worldbody><body name='root'><freejoint/><geom size='0.1'/>";
  std::string actuators;
  for (int i = 0; i < n; ++i) {
    std::string j = "j";  // (appends: GCC 12 warns falsely on "literal" + std::string)
    j.append(std::to_string(i));
    xml.append("<body pos='0.1 0 0'><joint name='").append(j);
    xml.append("' limited='true' range='-1 1'/><geom size='0.05'/>");
    actuators.append("<position joint='").append(j);
    actuators.append("' kp='10' ctrllimited='true' ctrlrange='-1 1'/>");
  }
  for (int i = 0; i < n; ++i) xml += "</body>";
  xml.append("</body></worldbody><actuator>").append(actuators).append("</actuator></mujoco>");
  const std::string path = ::testing::TempDir() + "/ros1_chain.xml";
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(xml.c_str(), f);
  std::fclose(f);
  char error[500] = "";
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  EXPECT_TRUE(m) << error;
  return m;
}

TEST(Ros1TransportConfig, TooManyActuatorsForTheDriversSlotsIsAConfigError) {
  if (!HaveRos1()) GTEST_SKIP() << "built without ROS 1";
  ModelPtr m = ChainModel(21);  // one more than LowCmd's 20 motors
  ASSERT_TRUE(m);
  EXPECT_NE(Error(Ros1(), m.get()).find("unitree_legged carries 20 motors"), std::string::npos);
}

TEST(Ros1TransportConfig, ABuildWithoutRos1SaysWhatToInstall) {
  if (HaveRos1()) GTEST_SKIP() << "built with ROS 1";
  ModelPtr m = testing::Go1PlannerModel();
  EXPECT_NE(Error(Ros1(), m.get()).find("install ros-core-dev"), std::string::npos);
}

}  // namespace
}  // namespace wbmppi
