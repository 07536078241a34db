// The DDS transport: Unitree's command crc against an independent byte-wise CRC-32 and the
// generated C structs, and the controller and robot ends in one process over Cyclone DDS, with a
// second reader of rt/lowcmd built from the IDL alone. The DDS tests run in a private network
// namespace on its loopback (nothing reaches the host's interfaces); skipped where none can be
// made.
#include "wbmppi/bridge/dds_transport.h"

#include <dds/dds.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "ros2_msgs.h"
#include "status_fields.h"
#include "test_models.h"
#include "unitree_go.h"
#include "unitree_hg.h"
#include "unitree_messages.h"
#include "wbmppi/config/config_error.h"

namespace wbmppi {
namespace {

// CRC-32/MPEG-2 byte by byte, most significant bit first: the textbook definition, independent
// of the word-wise UnitreeCrc32.
std::uint32_t ReferenceCrc(const std::vector<std::uint8_t>& bytes) {
  std::uint32_t crc = 0xFFFFFFFF;
  for (std::uint8_t b : bytes) {
    crc ^= std::uint32_t(b) << 24;
    for (int k = 0; k < 8; ++k) crc = (crc & 0x80000000u) ? (crc << 1) ^ 0x04C11DB7u : crc << 1;
  }
  return crc;
}

// The robot's crc from a struct's bytes: little-endian words, every word but the last, each
// word's bits most significant first (its bytes fed high to low).
std::uint32_t RobotCrc(const std::uint8_t* bytes, std::size_t size) {
  std::vector<std::uint8_t> stream;
  for (std::size_t w = 0; w + 4 < size; w += 4)
    for (int k = 3; k >= 0; --k) stream.push_back(bytes[w + k]);
  return ReferenceCrc(stream);
}

TEST(UnitreeCrc, TheReferenceIsCrc32Mpeg2) {
  // The catalogued check value of CRC-32/MPEG-2 (poly 04C11DB7, init FFFFFFFF, no reflection, no
  // final xor) over the ASCII digits 1..9.
  const std::string digits = "123456789";
  EXPECT_EQ(ReferenceCrc({digits.begin(), digits.end()}), 0x0376E6E7u);
  // By hand: the empty message leaves the initial value; one zero word shifts it through 32
  // divisions, which is the same as the reference over four zero bytes.
  EXPECT_EQ(ReferenceCrc({}), 0xFFFFFFFFu);
  const std::uint32_t zero = 0;
  EXPECT_EQ(UnitreeCrc32(&zero, 0), 0xFFFFFFFFu);
  EXPECT_EQ(UnitreeCrc32(&zero, 1), ReferenceCrc({0, 0, 0, 0}));
}

TEST(UnitreeCrc, WordsAreFedMostSignificantBitFirst) {
  // "12345678" as two little-endian words: the robot's crc sees 0x34333231, 0x38373635, i.e. the
  // bytes 4 3 2 1 8 7 6 5.
  const std::uint32_t words[2] = {0x34333231u, 0x38373635u};
  EXPECT_EQ(UnitreeCrc32(words, 2), ReferenceCrc({'4', '3', '2', '1', '8', '7', '6', '5'}));
  EXPECT_NE(UnitreeCrc32(words, 2), ReferenceCrc({'1', '2', '3', '4', '5', '6', '7', '8'}));
}

// Fills every byte of a struct with a pattern, then the fields we know, so that a layout
// difference shows in the comparison.
template <class T>
void Pattern(T* m) {
  auto* b = reinterpret_cast<std::uint8_t*>(m);
  std::memset(b, 0, sizeof(T));
  for (std::size_t i = 0; i < sizeof(T); ++i) b[i] = static_cast<std::uint8_t>(i * 37 + 11);
}

TEST(UnitreeLayout, GoLowCmdIsThePlainCStructOfTheIdl) {
  // Natural alignment: 3 bytes after each MotorCmd_.mode, 2 after bandwidth, 1 after gpio.
  EXPECT_EQ(sizeof(unitree_go_msg_dds__MotorCmd_), 36u);
  EXPECT_EQ(offsetof(unitree_go_msg_dds__LowCmd_, motor_cmd), 24u);
  EXPECT_EQ(offsetof(unitree_go_msg_dds__LowCmd_, bms_cmd), 744u);
  EXPECT_EQ(offsetof(unitree_go_msg_dds__LowCmd_, reserve), 804u);
  EXPECT_EQ(offsetof(unitree_go_msg_dds__LowCmd_, crc), 808u);
  ASSERT_EQ(sizeof(unitree_go_msg_dds__LowCmd_), kGoLowCmdBytes);

  unitree_go_msg_dds__LowCmd_ m;
  std::memset(&m, 0, sizeof(m));  // padding zero, as LayOut writes it
  m.head[0] = 0xFE;
  m.head[1] = 0xEF;
  m.level_flag = 0xFF;
  m.sn[1] = 0x01020304;
  m.bandwidth = 0xBEEF;
  for (int i = 0; i < 20; ++i) {
    m.motor_cmd[i].mode = static_cast<std::uint8_t>(i);
    m.motor_cmd[i].q = 0.1f * i;
    m.motor_cmd[i].kd = -1.5f * i;
    m.motor_cmd[i].reserve[2] = 1000u + i;
  }
  m.bms_cmd.off = 7;
  m.wireless_remote[39] = 0x55;
  m.led[0] = 1;
  m.fan[1] = 2;
  m.gpio = 3;
  m.reserve = 0xCAFEBABE;
  std::uint8_t laid[kGoLowCmdBytes];
  LayOut(m, laid);
  EXPECT_EQ(std::memcmp(laid, &m, sizeof(m)), 0);
  EXPECT_EQ(CommandCrc(m), RobotCrc(laid, sizeof(laid)));

  // The layout does not read the struct's padding: garbage there does not change the crc.
  unitree_go_msg_dds__LowCmd_ dirty;
  Pattern(&dirty);
  std::memcpy(&dirty.head, &m.head, sizeof(m.head));
  dirty.level_flag = m.level_flag;
  dirty.frame_reserve = m.frame_reserve;
  std::memcpy(dirty.sn, m.sn, sizeof(m.sn));
  std::memcpy(dirty.version, m.version, sizeof(m.version));
  dirty.bandwidth = m.bandwidth;
  for (int i = 0; i < 20; ++i) {
    auto& d = dirty.motor_cmd[i];
    const auto& s = m.motor_cmd[i];
    d.mode = s.mode;
    d.q = s.q, d.dq = s.dq, d.tau = s.tau, d.kp = s.kp, d.kd = s.kd;
    std::memcpy(d.reserve, s.reserve, sizeof(s.reserve));
  }
  dirty.bms_cmd = m.bms_cmd;
  std::memcpy(dirty.wireless_remote, m.wireless_remote, sizeof(m.wireless_remote));
  std::memcpy(dirty.led, m.led, sizeof(m.led));
  std::memcpy(dirty.fan, m.fan, sizeof(m.fan));
  dirty.gpio = m.gpio;
  dirty.reserve = m.reserve;
  EXPECT_EQ(CommandCrc(dirty), CommandCrc(m));
  // Any one field changed changes the crc; the crc field itself does not take part.
  dirty.crc = 12345;
  EXPECT_EQ(CommandCrc(dirty), CommandCrc(m));
  dirty.motor_cmd[11].kp = 20.0f;
  EXPECT_NE(CommandCrc(dirty), CommandCrc(m));
}

TEST(UnitreeLayout, HgLowCmdIsThePlainCStructOfTheIdl) {
  EXPECT_EQ(sizeof(unitree_hg_msg_dds__MotorCmd_), 28u);
  EXPECT_EQ(offsetof(unitree_hg_msg_dds__LowCmd_, motor_cmd), 4u);
  EXPECT_EQ(offsetof(unitree_hg_msg_dds__LowCmd_, crc), 1000u);
  ASSERT_EQ(sizeof(unitree_hg_msg_dds__LowCmd_), kHgLowCmdBytes);
  unitree_hg_msg_dds__LowCmd_ m;
  std::memset(&m, 0, sizeof(m));
  m.mode_pr = 1;
  m.mode_machine = 5;
  for (int i = 0; i < 35; ++i) {
    m.motor_cmd[i].mode = 1;
    m.motor_cmd[i].q = -0.3f * i;
    m.motor_cmd[i].tau = 2.0f;
    m.motor_cmd[i].reserve = 9u * i;
  }
  m.reserve[3] = 77;
  std::uint8_t laid[kHgLowCmdBytes];
  LayOut(m, laid);
  EXPECT_EQ(std::memcmp(laid, &m, sizeof(m)), 0);
  EXPECT_EQ(CommandCrc(m), RobotCrc(laid, sizeof(laid)));
}

// --- the two ends over DDS, in one process -------------------------------------------------

struct ControllerSide : ControllerEvents {
  std::vector<SensorSample> joints, imu, mocap;
  std::vector<std::int64_t> joint_stamps;
  std::vector<std::string> rejected;
  std::array<double, 3> box{};
  void OnJoints(const SensorSample& p, std::int64_t stamp) override {
    joints.push_back(p);
    joint_stamps.push_back(stamp);
  }
  void OnImu(const SensorSample& p, std::int64_t) override { imu.push_back(p); }
  void OnMocap(const SensorSample& p, bool box_valid, std::int64_t) override {
    mocap.push_back(p);
    if (box_valid) box = p.box_position;
  }
  void OnOperator(OperatorCommand) override {}
  void OnRejected(StateChannel, const char* field) override { rejected.emplace_back(field); }
};

struct RobotSide : RobotEvents {
  std::vector<PdCommand> targets;
  std::vector<std::int64_t> stamps;
  std::vector<std::string> rejected;
  std::vector<ControllerStatus> status;
  void OnTargets(const PdCommand& c, std::int64_t stamp) override {
    targets.push_back(c);
    stamps.push_back(stamp);
  }
  void OnTargetsRejected(const char* field) override { rejected.emplace_back(field); }
  void OnStatus(const ControllerStatus& s) override { status.push_back(s); }
};

// Repeats `step` until `done` (each try polls for 50 ms), at most 10 s: discovery on a fresh
// domain takes a moment, and volatile samples written before it are lost.
bool Until(const std::function<void()>& step, const std::function<bool()>& done) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < end) {
    step();
    if (done()) return true;
  }
  return false;
}

class DdsTransportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (unshare(CLONE_NEWNET) != 0)
      GTEST_SKIP() << "cannot create a network namespace (needs root / CAP_SYS_ADMIN)";
    ASSERT_EQ(std::system("ip link set lo up && ip link set lo multicast on && "
                          "ip route add 224.0.0.0/4 dev lo"),
              0);
    config_.transport = TransportKind::kDds;
    config_.dds.interface = "lo";
    // 1..100: a domain's ports (7400 + 250 d + ...) then stay below Linux's ephemeral range
    // (32768..), where a socket Cyclone opened on a kernel-chosen port may already sit (a domain
    // of 188 once failed to bind 54401 so). ROS 2 advises domain ids up to 101 for this reason.
    config_.dds.domain_id = 1 + static_cast<int>(getpid() % 100);
    model_ = testing::Go1PlannerModel();
  }

  SensorSample State(double t) const {
    SensorSample s;
    s.time = t;
    for (int i = 0; i < model_->nu; ++i) {
      s.q[i] = (i % 3 == 0 ? 0.05 : (i % 3 == 1 ? 0.9 : -1.8)) + 0.001 * i;
      s.qd[i] = 0.1 * i - 0.5;
    }
    s.gyro = {0.1, -0.2, 0.3};
    s.accel = {0.0, 0.5, 9.8};
    s.contact = {true, false, true, true};
    s.mocap = true;
    s.mocap_position = {1.0, -0.5, 0.27};
    s.mocap_quat = {std::cos(0.25), 0, 0, std::sin(0.25)};
    s.box_position = {2.0, 0.1, 0.18};
    return s;
  }

  PdCommand Command() const {
    PdCommand c;
    for (int i = 0; i < model_->nu; ++i) {
      c.q_des[i] = (i % 3 == 0 ? 0.0 : (i % 3 == 1 ? 0.8 : -1.6)) + 0.01 * i;
      c.qd_des[i] = 0.05 * i;
      c.kp[i] = 55;
      c.kd[i] = 3;
      c.tau_ff[i] = 0.25 * i - 1;
    }
    return c;
  }

  BridgeConfig config_;
  ModelPtr model_;
  const double tau_[kMaxJoints] = {1, 2, 3, 4, 5, 6, -1, -2, -3, -4, -5, -6};
  const double quat_[4] = {1, 0, 0, 0};
};

TEST_F(DdsTransportTest, StatesAndTargetsCrossWithTheirValuesAndStamps) {
  auto robot = MakeRobotTransport(config_, model_.get());
  auto controller = MakeControllerTransport(config_, model_.get());
  ControllerSide cs;
  RobotSide rs;
  const SensorSample s = State(0.010);
  ASSERT_TRUE(Until(
      [&] {
        robot->SendMocap(s, true);
        robot->SendImu(s, quat_, 0);
        robot->SendJoints(s, tau_, 0);
        controller->Poll(0.05, cs);
      },
      [&] { return !cs.joints.empty(); }));
  EXPECT_TRUE(cs.rejected.empty());
  EXPECT_EQ(cs.joint_stamps.back(), 10000);  // LowState_.tick 10 ms
  const SensorSample& j = cs.joints.back();
  EXPECT_DOUBLE_EQ(j.time, 0.010);
  for (int i = 0; i < model_->nu; ++i) {
    EXPECT_NEAR(j.q[i], s.q[i], 1e-6) << i;  // float32 on the wire
    EXPECT_NEAR(j.qd[i], s.qd[i], 1e-6) << i;
  }
  ASSERT_FALSE(cs.imu.empty());
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(cs.imu.back().gyro[k], s.gyro[k], 1e-6);
    EXPECT_NEAR(cs.imu.back().accel[k], s.accel[k], 1e-6);
  }
  for (int k = 0; k < 4; ++k) EXPECT_EQ(cs.imu.back().contact[k], s.contact[k]) << k;
  ASSERT_FALSE(cs.mocap.empty());
  for (int k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(cs.mocap.back().mocap_position[k], s.mocap_position[k]);
    EXPECT_DOUBLE_EQ(cs.box[k], s.box_position[k]);
  }
  for (int k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(cs.mocap.back().mocap_quat[k], s.mocap_quat[k]);

  // The answer carries the state's stamp back; the robot maps it to the state's exact time.
  const PdCommand c = Command();
  ASSERT_TRUE(Until(
      [&] {
        controller->SendTargets(c, 10000, 0);
        robot->Poll(0.05, rs);
      },
      [&] { return !rs.targets.empty(); }));
  EXPECT_TRUE(rs.rejected.empty());
  EXPECT_EQ(rs.stamps.back(), 10000);
  for (int i = 0; i < model_->nu; ++i) {
    EXPECT_NEAR(rs.targets.back().q_des[i], c.q_des[i], 1e-6) << i;
    EXPECT_NEAR(rs.targets.back().qd_des[i], c.qd_des[i], 1e-6) << i;
    EXPECT_NEAR(rs.targets.back().tau_ff[i], c.tau_ff[i], 1e-6) << i;
    EXPECT_EQ(rs.targets.back().kp[i], 55);
    EXPECT_EQ(rs.targets.back().kd[i], 3);
  }
  // The status as a DiagnosticArray.
  ControllerStatus st;
  st.mode = 1;
  st.reason = "tilt";
  st.planning_rate_hz = 99.5;
  st.iterations = 1234;
  st.rejected = 7;
  st.phase = 2;
  st.timestamp_us = 5000000;
  st.has_goal = true;
  st.final_goal = {0.5, -1.25};
  ASSERT_TRUE(Until(
      [&] {
        controller->SendStatus(st);
        robot->Poll(0.05, rs);
      },
      [&] { return !rs.status.empty(); }));
  EXPECT_EQ(rs.status.back().mode, 1);
  EXPECT_EQ(rs.status.back().reason, "tilt");
  EXPECT_DOUBLE_EQ(rs.status.back().planning_rate_hz, 99.5);
  EXPECT_EQ(rs.status.back().iterations, 1234);
  EXPECT_EQ(rs.status.back().rejected, 7);
  EXPECT_EQ(rs.status.back().phase, 2);
  EXPECT_EQ(rs.status.back().timestamp_us, 5000000);
  EXPECT_TRUE(rs.status.back().has_goal);
  EXPECT_DOUBLE_EQ(rs.status.back().final_goal[0], 0.5);
  EXPECT_DOUBLE_EQ(rs.status.back().final_goal[1], -1.25);
}

TEST(StatusFields, TheGoalIsReadOnlyWhenBothCoordinatesAreFiniteNumbers) {
  ControllerStatus st;
  st.phase = 3;
  st.has_goal = true;
  st.final_goal = {2.0, 0.125};
  ControllerStatus back;
  StatusFieldReader reader(&back);
  for (const auto& [key, value] : StatusFields(st)) reader.Field(key, value.c_str());
  reader.Finish();
  EXPECT_EQ(back.phase, 3);
  EXPECT_TRUE(back.has_goal);
  EXPECT_DOUBLE_EQ(back.final_goal[0], 2.0);
  EXPECT_DOUBLE_EQ(back.final_goal[1], 0.125);
  // Without a goal the fields are not sent.
  st.has_goal = false;
  for (const auto& [key, value] : StatusFields(st)) EXPECT_EQ(key.find("goal"), std::string::npos);
  // One coordinate missing, not a number, or not finite: no goal.
  for (const char* y : {"", "0.5m", "nan", "inf"}) {
    StatusFieldReader r(&back);
    r.Field("final_goal_x", "1.0");
    if (*y) r.Field("final_goal_y", y);
    r.Finish();
    EXPECT_FALSE(back.has_goal) << "y = '" << y << "'";
  }
}

TEST_F(DdsTransportTest, AnIndependentReaderOfTheIdlDecodesTheCommandAsTheRobotExpects) {
  // Actuators in reverse slots: actuator i drives motor 11 - i.
  for (int i = 0; i < model_->nu; ++i) config_.dds.motor_slots.push_back(model_->nu - 1 - i);
  auto controller = MakeControllerTransport(config_, model_.get());
  // A reader from the generated type alone, on the controller's domain and topic.
  const dds_entity_t participant =
      dds_create_participant(static_cast<dds_domainid_t>(config_.dds.domain_id), nullptr, nullptr);
  ASSERT_GT(participant, 0);
  const dds_entity_t topic = dds_create_topic(participant, &unitree_go_msg_dds__LowCmd__desc,
                                              "rt/lowcmd", nullptr, nullptr);
  ASSERT_GT(topic, 0);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(reader, 0);
  unitree_go_msg_dds__LowCmd_ got;
  const PdCommand c = Command();
  ASSERT_TRUE(Until(
      [&] {
        controller->SendTargets(c, 42000, 0);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      },
      [&] {
        void* samples[1] = {&got};
        dds_sample_info_t info;
        return dds_take(reader, samples, &info, 1, 1) == 1 && info.valid_data;
      }));
  EXPECT_EQ(got.head[0], 0xFE);
  EXPECT_EQ(got.head[1], 0xEF);
  EXPECT_EQ(got.level_flag, 0xFF);
  EXPECT_EQ(got.reserve, 42u);  // the answered state's tick [ms]
  for (int i = 0; i < model_->nu; ++i) {
    const auto& m = got.motor_cmd[model_->nu - 1 - i];
    EXPECT_EQ(m.mode, 0x01) << i;
    EXPECT_FLOAT_EQ(m.q, static_cast<float>(c.q_des[i])) << i;
    EXPECT_FLOAT_EQ(m.tau, static_cast<float>(c.tau_ff[i])) << i;
    EXPECT_FLOAT_EQ(m.kp, 55.0f);
  }
  for (int slot = model_->nu; slot < 20; ++slot) {  // unused motors: off, "stop" targets
    EXPECT_EQ(got.motor_cmd[slot].mode, 0) << slot;
    EXPECT_FLOAT_EQ(got.motor_cmd[slot].q, 2.146e9f);
    EXPECT_FLOAT_EQ(got.motor_cmd[slot].dq, 16000.0f);
    EXPECT_EQ(got.motor_cmd[slot].kp, 0.0f);
  }
  // The crc as the robot computes it from the plain C struct.
  std::uint8_t laid[kGoLowCmdBytes];
  LayOut(got, laid);
  EXPECT_EQ(got.crc, RobotCrc(laid, sizeof(laid)));
  dds_delete(participant);
}

TEST_F(DdsTransportTest, AWrongCrcIsRejectedAndNeverApplied) {
  auto robot = MakeRobotTransport(config_, model_.get());
  BridgeConfig bad = config_;
  bad.dds.corrupt_crc_every = 2;  // every second command
  auto controller = MakeControllerTransport(bad, model_.get());
  RobotSide rs;
  const PdCommand c = Command();
  ASSERT_TRUE(Until(
      [&] {
        controller->SendTargets(c, 0, 0);
        robot->Poll(0.05, rs);
      },
      [&] { return rs.targets.size() + rs.rejected.size() >= 4; }));
  // Linked: now exactly 20 more, alternating good and bad, two at a time: the reader keeps only
  // the last history_depth samples, 10 by default as in ROS 2's QoS.
  const std::size_t good0 = rs.targets.size(), bad0 = rs.rejected.size();
  for (int k = 0; k < 10; ++k) {
    const std::size_t before = rs.targets.size() + rs.rejected.size();
    controller->SendTargets(c, 0, 0);
    controller->SendTargets(c, 0, 0);
    Until([&] { robot->Poll(0.05, rs); },
          [&] { return rs.targets.size() + rs.rejected.size() >= before + 2; });
  }
  EXPECT_EQ(rs.targets.size() - good0, 10u);
  EXPECT_EQ(rs.rejected.size() - bad0, 10u);
  for (const std::string& r : rs.rejected) EXPECT_EQ(r, "lowcmd.crc");
}

TEST_F(DdsTransportTest, ASecondPublisherOnLowcmdIsRejected) {
  auto robot = MakeRobotTransport(config_, model_.get());
  auto first = MakeControllerTransport(config_, model_.get());
  auto second = MakeControllerTransport(config_, model_.get());
  RobotSide rs;
  const PdCommand c = Command();
  ASSERT_TRUE(Until(
      [&] {
        first->SendTargets(c, 0, 0);
        robot->Poll(0.05, rs);
      },
      [&] { return !rs.targets.empty(); }));
  const std::size_t accepted = rs.targets.size();
  ASSERT_TRUE(Until(
      [&] {
        second->SendTargets(c, 0, 0);
        robot->Poll(0.05, rs);
      },
      [&] { return !rs.rejected.empty(); }));
  EXPECT_EQ(rs.targets.size(), accepted);  // none of the second's applied
  for (const std::string& r : rs.rejected) EXPECT_EQ(r, "lowcmd: a second publisher");
}

TEST_F(DdsTransportTest, NonFiniteOrOutOfRangeStatesAreRejectedNotDelivered) {
  auto robot = MakeRobotTransport(config_, model_.get());
  auto controller = MakeControllerTransport(config_, model_.get());
  ControllerSide cs;
  SensorSample s = State(0.002);
  ASSERT_TRUE(Until(
      [&] {
        robot->SendImu(s, quat_, 0);
        robot->SendJoints(s, tau_, 0);
        controller->Poll(0.05, cs);
      },
      [&] { return !cs.joints.empty(); }));
  const std::size_t delivered = cs.joints.size(), imu = cs.imu.size();
  s.time = 0.004;
  s.q[4] = std::nan("");
  s.gyro[1] = std::numeric_limits<double>::infinity();
  robot->SendImu(s, quat_, 0);
  robot->SendJoints(s, tau_, 0);
  Until([&] { controller->Poll(0.05, cs); }, [&] { return cs.rejected.size() >= 2; });
  EXPECT_EQ(cs.joints.size(), delivered);
  EXPECT_EQ(cs.imu.size(), imu);
  ASSERT_EQ(cs.rejected.size(), 2u);
  EXPECT_EQ(cs.rejected[0], "lowstate.imu_state.gyroscope");
  EXPECT_EQ(cs.rejected[1], "lowstate.motor_state.q");
  const double not_unit[4] = {0.5, 0, 0, 0};  // |q| = 0.5
  s = State(0.006);
  robot->SendImu(s, not_unit, 0);
  robot->SendJoints(s, tau_, 0);
  Until([&] { controller->Poll(0.05, cs); }, [&] { return cs.joints.size() > delivered; });
  EXPECT_EQ(cs.rejected.back(), "lowstate.imu_state.quaternion");
  EXPECT_EQ(cs.imu.size(), imu);  // the IMU part rejected, the encoders delivered
}

// --- the ros2_control profile ------------------------------------------------------------

// A writer of one ROS 2 type on the test's domain, built from the IDL alone (a stand-in for a
// ROS 2 driver's joint_state_broadcaster), and a reader likewise.
struct RawEndpoint {
  dds_entity_t participant = 0, topic = 0, entity = 0;
  RawEndpoint(int domain, const dds_topic_descriptor_t* type, const char* name, bool writer) {
    participant = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
    topic = dds_create_topic(participant, type, name, nullptr, nullptr);
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    entity = writer ? dds_create_writer(participant, topic, qos, nullptr)
                    : dds_create_reader(participant, topic, qos, nullptr);
    dds_delete_qos(qos);
  }
  ~RawEndpoint() { dds_delete(participant); }
};

TEST_F(DdsTransportTest, Ros2ControlMatchesJointsByNameAndCarriesTheStampInTheLayout) {
  config_.dds.profile = DdsProfile::kRos2Control;
  auto controller = MakeControllerTransport(config_, model_.get());
  RawEndpoint driver(config_.dds.domain_id, &sensor_msgs_msg_dds__JointState__desc,
                     "rt/joint_states", true);
  ASSERT_GT(driver.entity, 0);
  // The driver lists the joints in its own order (reversed) and one joint the model lacks.
  const int n = model_->nu;
  std::vector<std::string> names;
  std::vector<double> q, qd, tau;
  names.push_back("lidar_tilt");
  q.push_back(0.3), qd.push_back(0), tau.push_back(0);
  for (int i = n - 1; i >= 0; --i) {
    names.push_back(mj_id2name(model_.get(), mjOBJ_JOINT, model_->actuator_trnid[2 * i]));
    q.push_back(State(0).q[i]);
    qd.push_back(State(0).qd[i]);
    tau.push_back(0);
  }
  std::vector<char*> name_ptrs;
  for (auto& x : names) name_ptrs.push_back(x.data());
  auto write = [&](std::uint32_t count, std::int32_t sec) {
    char frame[] = "";
    sensor_msgs_msg_dds__JointState_ m{};
    m.header.stamp.sec = sec;
    m.header.frame_id = frame;
    auto seq = [&](auto& f, auto* b) {
      f._maximum = f._length = count;
      f._buffer = b;
      f._release = false;
    };
    seq(m.name, name_ptrs.data());
    seq(m.position, q.data());
    seq(m.velocity, qd.data());
    seq(m.effort, tau.data());
    dds_write(driver.entity, &m);
  };
  ControllerSide cs;
  ASSERT_TRUE(Until(
      [&] {
        write(static_cast<std::uint32_t>(names.size()), 3);
        controller->Poll(0.05, cs);
      },
      [&] { return !cs.joints.empty(); }));
  EXPECT_EQ(cs.joint_stamps.back(), 3000000);
  for (int i = 0; i < n; ++i) {
    EXPECT_DOUBLE_EQ(cs.joints.back().q[i], State(0).q[i]) << i;
    EXPECT_DOUBLE_EQ(cs.joints.back().qd[i], State(0).qd[i]) << i;
  }
  // A state that lacks one of the model's joints is rejected, not delivered.
  const std::size_t delivered = cs.joints.size();
  Until([&] { write(static_cast<std::uint32_t>(names.size()) - 1, 4), controller->Poll(0.05, cs); },
        [&] { return !cs.rejected.empty(); });
  EXPECT_EQ(cs.joints.size(), delivered);
  ASSERT_FALSE(cs.rejected.empty());
  EXPECT_EQ(cs.rejected.front(), "joint_states.name (a joint of the model is missing)");

  // The targets as a forward position controller reads them: one per joint, actuator order.
  RawEndpoint commands(config_.dds.domain_id, &std_msgs_msg_dds__Float64MultiArray__desc,
                       "rt/forward_position_controller/commands", false);
  const PdCommand c = Command();
  std_msgs_msg_dds__Float64MultiArray_* got = nullptr;
  void* samples[1] = {nullptr};
  dds_sample_info_t info;
  ASSERT_TRUE(Until(
      [&] {
        controller->SendTargets(c, 3000000, 0);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      },
      [&] {
        samples[0] = nullptr;
        const int k = dds_take(commands.entity, samples, &info, 1, 1);
        got = static_cast<std_msgs_msg_dds__Float64MultiArray_*>(samples[0]);
        if (k == 1 && info.valid_data) return true;
        if (k > 0) dds_return_loan(commands.entity, samples, k);
        return false;
      }));
  ASSERT_EQ(got->data._length, static_cast<std::uint32_t>(n));
  for (int i = 0; i < n; ++i) EXPECT_DOUBLE_EQ(got->data._buffer[i], c.q_des[i]) << i;
  EXPECT_EQ(got->layout.data_offset, 0u);
  ASSERT_EQ(got->layout.dim._length, 1u);
  EXPECT_STREQ(got->layout.dim._buffer[0].label, "stamp_us=3000000");
  dds_return_loan(commands.entity, samples, 1);
}

TEST_F(DdsTransportTest, Ros2ControlRobotAppliesItsOwnGainsAndRejectsWrongLengths) {
  config_.dds.profile = DdsProfile::kRos2Control;
  auto robot = MakeRobotTransport(config_, model_.get());
  auto controller = MakeControllerTransport(config_, model_.get());
  ControllerSide cs;
  RobotSide rs;
  const SensorSample s = State(0.5);
  ASSERT_TRUE(Until(
      [&] {
        robot->SendImu(s, quat_, 0);
        robot->SendJoints(s, tau_, 0);
        controller->Poll(0.05, cs);
      },
      [&] { return !cs.joints.empty() && !cs.imu.empty(); }));
  for (int k = 0; k < 4; ++k) EXPECT_FALSE(cs.imu.back().contact[k]);  // no contact in ros2_control
  EXPECT_NEAR(cs.imu.back().gyro[2], s.gyro[2], 1e-12);                // float64 on the wire
  const PdCommand c = Command();
  ASSERT_TRUE(Until(
      [&] {
        controller->SendTargets(c, 500000, 0);
        robot->Poll(0.05, rs);
      },
      [&] { return !rs.targets.empty(); }));
  EXPECT_EQ(rs.stamps.back(), 500000);
  // The Go1 model's servos: kp 55 from the position actuators, kd 3 as joint damping.
  for (int i = 0; i < model_->nu; ++i) {
    EXPECT_DOUBLE_EQ(rs.targets.back().q_des[i], c.q_des[i]);
    EXPECT_DOUBLE_EQ(rs.targets.back().kp[i], 55);
    EXPECT_DOUBLE_EQ(rs.targets.back().kd[i], 3);
    EXPECT_EQ(rs.targets.back().tau_ff[i], 0);  // positions only
  }
  // Too few targets: rejected, never applied.
  RawEndpoint other(config_.dds.domain_id, &std_msgs_msg_dds__Float64MultiArray__desc,
                    "rt/forward_position_controller/commands", true);
  double three[3] = {0, 0.9, -1.8};
  std_msgs_msg_dds__Float64MultiArray_ m{};
  m.data._maximum = m.data._length = 3;
  m.data._buffer = three;
  m.data._release = false;
  const std::size_t applied = rs.targets.size();
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // the first publisher is idle
  ASSERT_TRUE(Until(
      [&] {
        dds_write(other.entity, &m);
        robot->Poll(0.05, rs);
      },
      [&] { return !rs.rejected.empty(); }));
  EXPECT_EQ(rs.targets.size(), applied);
  EXPECT_EQ(rs.rejected.front(), "commands.data (one target per joint, no offset)");
}

TEST_F(DdsTransportTest, TheEstimateGoesOutOnTfAsRos2ReadsIt) {
  auto controller = MakeControllerTransport(config_, model_.get());
  RawEndpoint tf(config_.dds.domain_id, &tf2_msgs_msg_dds__TFMessage__desc, "rt/tf", false);
  const double p[3] = {1.5, -0.25, 0.27}, q[4] = {std::cos(0.3), 0, 0, std::sin(0.3)};
  void* samples[1] = {nullptr};
  dds_sample_info_t info;
  ASSERT_TRUE(Until(
      [&] {
        controller->SendEstimate(p, q, 2500000);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      },
      [&] {
        samples[0] = nullptr;
        const int k = dds_take(tf.entity, samples, &info, 1, 1);
        if (k == 1 && info.valid_data) return true;
        if (k > 0) dds_return_loan(tf.entity, samples, k);
        return false;
      }));
  const auto& m = *static_cast<const tf2_msgs_msg_dds__TFMessage_*>(samples[0]);
  ASSERT_EQ(m.transforms._length, 1u);
  const auto& t = m.transforms._buffer[0];
  EXPECT_STREQ(t.header.frame_id, "world");
  EXPECT_STREQ(t.child_frame_id, "base");
  EXPECT_EQ(t.header.stamp.sec, 2);
  EXPECT_EQ(t.header.stamp.nanosec, 500000000u);
  EXPECT_DOUBLE_EQ(t.transform.translation.x, 1.5);
  EXPECT_DOUBLE_EQ(t.transform.translation.y, -0.25);
  EXPECT_DOUBLE_EQ(t.transform.rotation.w, q[0]);  // ROS order x y z w
  EXPECT_DOUBLE_EQ(t.transform.rotation.z, q[3]);
  dds_return_loan(tf.entity, samples, 1);
}

TEST(DdsTransportConfig, Ros2ControlNeedsPositionServos) {
  BridgeConfig c;
  c.transport = TransportKind::kDds;
  c.dds.profile = DdsProfile::kRos2Control;
  ModelPtr motor = testing::ExplodingModel();  // a plain motor
  try {
    MakeRobotTransport(c, motor.get());
    FAIL() << "a torque motor accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("not a position servo"), std::string::npos) << e.what();
  }
}

TEST(DdsTransportConfig, AModelThatDoesNotFitTheProfileOrSlotsIsAConfigError) {
  BridgeConfig c;
  c.transport = TransportKind::kDds;
  ModelPtr m = testing::Go1PlannerModel();
  c.dds.motor_slots = {0, 1, 2};
  try {
    MakeControllerTransport(c, m.get());
    FAIL() << "three slots for twelve actuators accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bridge.dds.motor_slots"), std::string::npos) << e.what();
  }
  c.dds.motor_slots = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 10};
  try {
    MakeRobotTransport(c, m.get());
    FAIL() << "a slot used twice accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("used twice"), std::string::npos) << e.what();
  }
  c.dds.motor_slots.clear();
  c.dds.lowcmd_topic = "rt/low cmd";
  try {
    MakeRobotTransport(c, m.get());
    FAIL() << "a topic name with a space accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bridge.dds.lowcmd_topic"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wbmppi
