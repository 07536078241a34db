// LCM messages: round trips, validation of every field, and fuzzing of decoding and validation.
#include "wbmppi/bridge/messages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "controller_status_lcmt.hpp"
#include "test_models.h"
#include "wbmppi/bridge/lcm_transport.h"
#include "wbmppi/config/config_error.h"

namespace wbmppi {
namespace {

MessageLimits Limits() {
  MessageLimits l;
  for (int j = 0; j < 12; ++j) {
    l.q_lo[j] = -3.0;
    l.q_hi[j] = 3.0;
  }
  return l;
}

pd_tau_targets_lcmt ValidTargets() {
  PdCommand c;
  c.kp.fill(55);
  c.kd.fill(3);
  for (int j = 0; j < 12; ++j) c.q_des[j] = 0.1 * j - 0.5;
  pd_tau_targets_lcmt m;
  ToMessage(c, 1234, 7, &m);
  return m;
}

TEST(MessagesTest, TargetsRoundTripThroughTheWireFormat) {
  const pd_tau_targets_lcmt m = ValidTargets();
  std::vector<char> buf(m.getEncodedSize());
  ASSERT_EQ(m.encode(buf.data(), 0, buf.size()), static_cast<int>(buf.size()));
  pd_tau_targets_lcmt back;
  ASSERT_EQ(back.decode(buf.data(), 0, buf.size()), static_cast<int>(buf.size()));
  const PdCommand c = FromMessage(back);
  for (int j = 0; j < 12; ++j) {
    EXPECT_EQ(c.q_des[j], 0.1 * j - 0.5);
    EXPECT_EQ(c.kp[j], 55);
    EXPECT_EQ(c.kd[j], 3);
  }
  EXPECT_EQ(back.timestamp_us, 1234);
  EXPECT_EQ(back.id, 7);
  EXPECT_EQ(Check(back, Limits()), nullptr);
}

TEST(MessagesTest, SensorSampleRoundTrip) {
  SensorSample s;
  s.time = 1.25;
  s.mocap = true;
  s.mocap_position = {1, 2, 0.3};
  s.mocap_quat = {1, 0, 0, 0};
  s.box_position = {2, 0, 0.18};
  s.gyro = {0.1, -0.2, 0.3};
  s.accel = {0, 0, 9.81};
  for (int j = 0; j < 12; ++j) {
    s.q[j] = 0.05 * j;
    s.qd[j] = -0.1 * j;
  }
  s.contact = {true, false, false, true};
  double tau[12] = {};
  const double quat[4] = {1, 0, 0, 0};
  leg_control_data_lcmt leg;
  state_estimator_lcmt imu;
  mocap_pose_lcmt mocap;
  ToMessages(s, tau, quat, 3, &leg, &imu, &mocap);
  EXPECT_EQ(leg.timestamp_us, 1250000);
  EXPECT_EQ(Check(leg, Limits()), nullptr);
  EXPECT_EQ(Check(imu, Limits()), nullptr);
  EXPECT_EQ(Check(mocap, Limits()), nullptr);
  SensorSample r;
  FromMessage(leg, &r);
  FromMessage(imu, &r);
  FromMessage(mocap, &r);
  EXPECT_DOUBLE_EQ(r.time, 1.25);
  EXPECT_TRUE(r.mocap);
  for (int j = 0; j < 12; ++j) {
    EXPECT_NEAR(r.q[j], s.q[j], 1e-7);  // float on the wire
    EXPECT_NEAR(r.qd[j], s.qd[j], 1e-6);
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.gyro[i], s.gyro[i], 1e-7);
    EXPECT_EQ(r.mocap_position[i], s.mocap_position[i]);
    EXPECT_EQ(r.box_position[i], s.box_position[i]);
  }
  EXPECT_EQ(r.contact, s.contact);
}

TEST(MessagesTest, EveryTargetsFieldIsChecked) {
  const MessageLimits l = Limits();
  auto bad = [&](auto mutate) {
    pd_tau_targets_lcmt m = ValidTargets();
    mutate(m);
    return Check(m, l);
  };
  EXPECT_STREQ(bad([](auto& m) { m.q_des[3] = NAN; }), "q_des");
  EXPECT_STREQ(bad([](auto& m) { m.q_des[3] = 3.5; }), "q_des");
  EXPECT_STREQ(bad([](auto& m) { m.qd_des[0] = INFINITY; }), "qd_des");
  EXPECT_STREQ(bad([](auto& m) { m.tau_ff[11] = 1e3; }), "tau_ff");
  EXPECT_STREQ(bad([](auto& m) { m.kp[2] = -1; }), "kp");
  EXPECT_STREQ(bad([](auto& m) { m.kp[2] = NAN; }), "kp");
  EXPECT_STREQ(bad([](auto& m) { m.kd[2] = 100; }), "kd");
  EXPECT_STREQ(bad([](auto& m) { m.timestamp_us = -1; }), "timestamp_us");
  // A target outside the range is harmless where kp is 0 (damping): accepted; NaN never is.
  EXPECT_EQ(bad([](auto& m) {
              m.kp[4] = 0;
              m.q_des[4] = 10;
            }),
            nullptr);
  EXPECT_STREQ(bad([](auto& m) {
                 m.kp[4] = 0;
                 m.q_des[4] = NAN;
               }),
               "q_des");
}

TEST(MessagesTest, StateMessagesRejectNonFiniteAndOutOfRange) {
  const MessageLimits l = Limits();
  leg_control_data_lcmt leg{};
  EXPECT_EQ(Check(leg, l), nullptr);
  leg.qd[5] = NAN;
  EXPECT_STREQ(Check(leg, l), "qd");
  leg = {};
  leg.q[0] = -4;
  EXPECT_STREQ(Check(leg, l), "q");
  state_estimator_lcmt imu{};
  imu.quat[0] = 1;
  EXPECT_EQ(Check(imu, l), nullptr);
  imu.quat[0] = 1.2f;
  EXPECT_STREQ(Check(imu, l), "quat");
  imu.quat[0] = 1;
  imu.aBody[2] = NAN;
  EXPECT_STREQ(Check(imu, l), "aBody");
  imu.aBody[2] = 0;
  imu.contact_estimate[1] = 2;
  EXPECT_STREQ(Check(imu, l), "contact_estimate");
  mocap_pose_lcmt mocap{};
  mocap.quat[0] = 1;
  EXPECT_EQ(Check(mocap, l), nullptr);
  mocap.box_valid = 1;
  mocap.box_position[1] = NAN;
  EXPECT_STREQ(Check(mocap, l), "box_position");
  mocap.box_valid = 0;  // not tracked: its fields are ignored
  EXPECT_EQ(Check(mocap, l), nullptr);
  mocap.position[2] = INFINITY;
  EXPECT_STREQ(Check(mocap, l), "position");
  controller_command_lcmt cmd{};
  EXPECT_STREQ(Check(cmd), "command");
  cmd.command = 2;
  EXPECT_EQ(Check(cmd), nullptr);
}

TEST(MessagesTest, BridgeUrlMustBeAnLcmUrl) {
  EXPECT_NO_THROW(CheckBridgeUrl("udpm://239.255.76.67:7667?ttl=0"));
  EXPECT_NO_THROW(CheckBridgeUrl("memq://"));
  try {
    CheckBridgeUrl("tcp://10.0.0.1:80");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("field 'bridge.url'"), std::string::npos);
  }
}

TEST(MessagesTest, LimitsFromTheGo1ModelWidenTheJointRanges) {
  const ModelPtr m = testing::Go1PlannerModel();
  const MessageLimits l = MessageLimits::FromModel(m.get(), 0.2);
  EXPECT_NEAR(l.q_lo[2], -2.818 - 0.2, 1e-9);  // FR calf
  EXPECT_NEAR(l.q_hi[2], -0.888 + 0.2, 1e-9);
}

// Fuzz: random bytes never crash decoding; whatever decodes is either valid or rejected, and
// validation agrees with an independent re-statement of the rules.
bool IndependentTargetsValid(const pd_tau_targets_lcmt& m, const MessageLimits& l) {
  for (int j = 0; j < 12; ++j) {
    if (!std::isfinite(m.q_des[j]) || !std::isfinite(m.qd_des[j]) || !std::isfinite(m.kp[j]) ||
        !std::isfinite(m.kd[j]) || !std::isfinite(m.tau_ff[j]))
      return false;
    if (m.kp[j] < 0 || m.kp[j] > l.kp_max || m.kd[j] < 0 || m.kd[j] > l.kd_max) return false;
    if (m.kp[j] > 0 && (m.q_des[j] < l.q_lo[j] || m.q_des[j] > l.q_hi[j])) return false;
    if (std::abs(m.qd_des[j]) > l.qd_max || std::abs(m.tau_ff[j]) > l.tau_max) return false;
  }
  for (double c : m.se_contactState)
    if (!(std::abs(c) <= 1.0)) return false;
  return m.timestamp_us >= 0;
}

TEST(MessagesFuzzTest, RandomBytesDecodeSafelyAndValidateConsistently) {
  const MessageLimits l = Limits();
  std::mt19937_64 rng(12345);
  const pd_tau_targets_lcmt valid = ValidTargets();
  std::vector<char> good(valid.getEncodedSize());
  valid.encode(good.data(), 0, good.size());
  int decoded = 0, accepted = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<char> buf;
    if (trial % 2 == 0) {  // pure noise of random length
      buf.resize(rng() % (2 * good.size()));
      for (char& c : buf) c = static_cast<char>(rng());
    } else {  // a valid message with a few bytes flipped (keeps the fingerprint often)
      buf = good;
      for (int k = 0; k < 1 + static_cast<int>(rng() % 4); ++k)
        buf[8 + rng() % (buf.size() - 8)] = static_cast<char>(rng());
    }
    pd_tau_targets_lcmt m;
    if (m.decode(buf.data(), 0, buf.size()) < 0) continue;
    ++decoded;
    const bool ok = Check(m, l) == nullptr;
    ASSERT_EQ(ok, IndependentTargetsValid(m, l)) << "trial " << trial;
    accepted += ok;
  }
  EXPECT_GT(decoded, 1000);  // the bit-flip half decodes: the checks were exercised
  EXPECT_GT(accepted, 0);
  EXPECT_LT(accepted, decoded);
}

TEST(MessagesFuzzTest, RandomFieldValuesAreAcceptedExactlyWhenInRange) {
  const MessageLimits l = Limits();
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double specials[] = {NAN, INFINITY, -INFINITY, 1e300, -0.0};
  int accepted = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    pd_tau_targets_lcmt m = ValidTargets();
    double* fields[] = {m.q_des, m.qd_des, m.kp, m.kd, m.tau_ff};
    const int f = rng() % 5, j = rng() % 12;
    const double scale[] = {4.0, 80.0, 250.0, 25.0, 120.0};
    fields[f][j] = rng() % 10 == 0 ? specials[rng() % 5] : u(rng) * scale[f];
    if (rng() % 5 == 0) m.kp[rng() % 12] = 0;
    const bool ok = Check(m, l) == nullptr;
    ASSERT_EQ(ok, IndependentTargetsValid(m, l)) << "field " << f << " joint " << j;
    accepted += ok;
  }
  EXPECT_GT(accepted, 2000);
  EXPECT_LT(accepted, 18000);
}

}  // namespace
}  // namespace wbmppi

namespace wbmppi {
namespace {

TEST(MessagesTest, AStatusWithANegativeOrOverlongStringLengthIsRefusedBeforeDecoding) {
  // lcm-gen's decoder overflows on a negative string length (found by fuzz/lcm_messages_fuzz.cc);
  // the robot transport checks both lengths first.
  controller_status_lcmt m{};
  m.reason = "tilt";
  m.last_error = "none";
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  ASSERT_GT(m.encode(buf.data(), 0, static_cast<int>(buf.size())), 0);
  EXPECT_TRUE(StatusStringsFit(buf.data(), static_cast<std::int64_t>(buf.size())));
  EXPECT_FALSE(StatusStringsFit(buf.data(), static_cast<std::int64_t>(buf.size()) - 1));
  auto set_length = [](std::vector<std::uint8_t> b, std::size_t at, std::uint32_t v) {
    const std::uint8_t be[4] = {static_cast<std::uint8_t>(v >> 24),
                                static_cast<std::uint8_t>(v >> 16),
                                static_cast<std::uint8_t>(v >> 8), static_cast<std::uint8_t>(v)};
    std::copy(be, be + 4, b.begin() + static_cast<std::ptrdiff_t>(at));
    return b;
  };
  // reason's length sits after the hash (8), timestamp (8) and mode (1): 5 = "tilt" + NUL.
  ASSERT_EQ(buf[20], 5);
  EXPECT_FALSE(StatusStringsFit(set_length(buf, 17, 0x80000000u).data(), buf.size()));
  EXPECT_FALSE(StatusStringsFit(set_length(buf, 17, 0).data(), buf.size()));
  EXPECT_FALSE(StatusStringsFit(set_length(buf, 17, 1000).data(), buf.size()));
  // last_error's length: after reason's 5 bytes and 40 bytes of numbers.
  const std::size_t error_at = 21 + 5 + 40;
  ASSERT_EQ(buf[error_at + 3], 5);
  EXPECT_FALSE(StatusStringsFit(set_length(buf, error_at, 0xFFFFFFFFu).data(), buf.size()));
}

}  // namespace
}  // namespace wbmppi
