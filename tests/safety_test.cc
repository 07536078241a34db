// Unit tests of each safety check (ros_control style: exact values and exact timing).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "wbmppi/config/config_error.h"
#include "wbmppi/safety/joint_limit_clamp.h"
#include "wbmppi/safety/pd_command.h"
#include "wbmppi/safety/safety_supervisor.h"
#include "wbmppi/safety/tilt_check.h"
#include "wbmppi/safety/torque_limit.h"
#include "wbmppi/safety/watchdog.h"

namespace wbmppi {
namespace {

constexpr int kJoints = 12;  // the Go1's

// Per-joint limits (one per joint) and command entries (the joints set, the rest of the fixed
// capacity 0).
std::vector<double> Limits(double x) { return std::vector<double>(kJoints, x); }
std::array<double, kMaxJoints> Filled(double x) {
  std::array<double, kMaxJoints> a{};
  std::fill(a.begin(), a.begin() + kJoints, x);
  return a;
}

TEST(PdCommandTest, TorqueIsThePdLaw) {
  PdCommand c;
  c.q_des[3] = 1.0;
  c.qd_des[3] = 0.5;
  c.kp[3] = 20;
  c.kd[3] = 2;
  c.tau_ff[3] = 0.25;
  // 20 (1 - 0.4) + 2 (0.5 - (-1)) + 0.25 = 12 + 3 + 0.25
  EXPECT_DOUBLE_EQ(c.Torque(3, 0.4, -1.0), 15.25);
}

TEST(PdCommandTest, DampingCommandHasNoStiffnessAndTheGivenDamping) {
  const PdCommand c = DampingCommand(3.0);
  EXPECT_TRUE(c.IsDamping());
  for (int j = 0; j < 12; ++j) {
    EXPECT_EQ(c.kp[j], 0.0);
    EXPECT_EQ(c.kd[j], 3.0);
    EXPECT_DOUBLE_EQ(c.Torque(j, 0.7, 2.0), -6.0);  // pure damping: -kd qd
  }
}

TEST(JointLimitClampTest, ClampsToLimitsLessMarginAndCounts) {
  const JointLimitClamp clamp(Limits(-1.0), Limits(2.0), 0.1);
  PdCommand c;
  c.q_des = Filled(0.5);
  c.q_des[0] = -5.0;
  c.q_des[1] = 1.95;  // inside the limit but inside the margin too
  c.q_des[2] = 1.9;   // exactly at the clamped bound: untouched
  EXPECT_EQ(clamp.Apply(&c), 2);
  EXPECT_DOUBLE_EQ(c.q_des[0], -0.9);
  EXPECT_DOUBLE_EQ(c.q_des[1], 1.9);
  EXPECT_DOUBLE_EQ(c.q_des[2], 1.9);
  EXPECT_DOUBLE_EQ(c.q_des[3], 0.5);
}

TEST(JointLimitClampTest, RejectsAMarginThatLeavesNoRange) {
  EXPECT_THROW(JointLimitClamp(Limits(-0.1), Limits(0.1), 0.1), ConfigError);
  EXPECT_THROW(JointLimitClamp(Limits(-1), Limits(1), -0.1), ConfigError);
}

TEST(TorqueLimitTest, CommandsWithinTheLimitAreUntouched) {
  const TorqueLimit limit(Limits(10.0), 0.0);
  PdCommand c;
  c.kp = Filled(50);
  c.kd = Filled(2);
  c.q_des = Filled(0.1);
  const std::array<double, 12> q{}, qd{};
  const PdCommand before = c;
  EXPECT_EQ(limit.Apply(&c, q.data(), qd.data()), 0);  // 50 x 0.1 = 5 N m
  EXPECT_EQ(c.q_des, before.q_des);
}

TEST(TorqueLimitTest, MovesTheTargetSoTheTorqueEqualsTheLimit) {
  const TorqueLimit limit(Limits(10.0), 0.0);
  PdCommand c;
  c.kp = Filled(50);
  c.kd = Filled(2);
  c.q_des = Filled(1.0);  // 50 N m wanted
  c.q_des[5] = -1.0;      // -50 N m wanted
  std::array<double, 12> q{}, qd{};
  qd[5] = 1.0;
  EXPECT_EQ(limit.Apply(&c, q.data(), qd.data()), 12);
  EXPECT_DOUBLE_EQ(c.Torque(0, q[0], qd[0]), 10.0);
  EXPECT_DOUBLE_EQ(c.q_des[0], 0.2);
  EXPECT_NEAR(c.Torque(5, q[5], qd[5]), -10.0, 1e-12);
  EXPECT_NEAR(c.q_des[5], (-10.0 + 2.0) / 50.0, 1e-12);  // the damping part is kept
}

TEST(TorqueLimitTest, PowerLimitBoundsDeliveredPowerOnly) {
  const TorqueLimit limit(Limits(30.0), 20.0);  // 20 W per joint
  std::array<double, 12> q{}, qd{};
  qd.fill(4.0);  // at 4 rad/s the power bound is 5 N m
  EXPECT_DOUBLE_EQ(limit.Bound(0, 8.0, 4.0), 5.0);
  EXPECT_DOUBLE_EQ(limit.Bound(0, -8.0, 4.0), 30.0);  // braking: torque limit only
  PdCommand drive;
  drive.kp = Filled(10);
  drive.q_des = Filled(1.0);  // +10 N m at qd +4: 40 W
  EXPECT_EQ(limit.Apply(&drive, q.data(), qd.data()), 12);
  EXPECT_NEAR(drive.Torque(0, 0, 4.0) * 4.0, 20.0, 1e-12);
  PdCommand brake = DampingCommand(3.0);  // -12 N m at +4 rad/s: absorbs power
  EXPECT_EQ(limit.Apply(&brake, q.data(), qd.data()), 0);
  EXPECT_TRUE(brake.IsDamping());
}

TEST(TorqueLimitTest, WithoutStiffnessTheFeedForwardIsLimited) {
  const TorqueLimit limit(Limits(5.0), 0.0);
  PdCommand c;
  c.tau_ff = Filled(8.0);
  const std::array<double, 12> q{}, qd{};
  EXPECT_EQ(limit.Apply(&c, q.data(), qd.data()), 12);
  EXPECT_DOUBLE_EQ(c.tau_ff[0], 5.0);
}

TEST(TorqueLimitTest, RejectsNonPositiveLimits) {
  EXPECT_THROW(TorqueLimit(Limits(0.0), 0.0), ConfigError);
}

TEST(WatchdogTest, ExpiresStrictlyAfterTheTimeout) {
  Watchdog w(0.25);                // binary-exact times: the boundary is tested exactly
  EXPECT_FALSE(w.Expired(100.0));  // never fed: not expired (the caller waits)
  w.Feed(1.0);
  EXPECT_FALSE(w.Expired(1.0));
  EXPECT_FALSE(w.Expired(1.25));
  EXPECT_TRUE(w.Expired(1.2501));
  w.Feed(1.5);
  EXPECT_FALSE(w.Expired(1.75));
  EXPECT_TRUE(w.Expired(1.76));
  EXPECT_DOUBLE_EQ(w.last(), 1.5);
  EXPECT_THROW(Watchdog(0.0), ConfigError);
}

TEST(TiltCheckTest, RollAndPitchOfKnownRotations) {
  const double a = 0.3;
  const double roll_q[4] = {std::cos(a / 2), std::sin(a / 2), 0, 0};
  const double pitch_q[4] = {std::cos(a / 2), 0, std::sin(a / 2), 0};
  const double yaw_q[4] = {std::cos(1.0), 0, 0, std::sin(1.0)};  // 2 rad of yaw
  double r = 0, p = 0;
  RollPitch(roll_q, &r, &p);
  EXPECT_NEAR(r, a, 1e-12);
  EXPECT_NEAR(p, 0, 1e-12);
  RollPitch(pitch_q, &r, &p);
  EXPECT_NEAR(r, 0, 1e-12);
  EXPECT_NEAR(p, a, 1e-12);
  RollPitch(yaw_q, &r, &p);
  EXPECT_NEAR(r, 0, 1e-12);
  EXPECT_NEAR(p, 0, 1e-12);
  EXPECT_FALSE(Tilted(yaw_q, 0.5));  // heading never counts as tilt
}

TEST(TiltCheckTest, ThresholdIsInclusiveAndNanIsTilted) {
  const double just_below[4] = {std::cos(0.249), std::sin(0.249), 0, 0};  // roll 0.498
  const double above[4] = {std::cos(0.26), 0, -std::sin(0.26), 0};        // pitch -0.52
  EXPECT_FALSE(Tilted(just_below, 0.5));
  EXPECT_TRUE(Tilted(above, 0.5));
  const double nan_q[4] = {std::nan(""), 0, 0, 0};
  EXPECT_TRUE(Tilted(nan_q, 0.5));
}

TEST(SafetySupervisorTest, WaitsForTheFirstFreshState) {
  SafetySupervisor s(SafetyConfig{});
  EXPECT_EQ(s.Update(0.0, false, true, false), SafetyMode::kWaiting);
  EXPECT_EQ(s.Update(0.1, true, false, false), SafetyMode::kRunning);
  ASSERT_EQ(s.transitions().size(), 1u);
  EXPECT_EQ(s.transitions()[0].time, 0.1);
  EXPECT_STREQ(s.transitions()[0].reason, "first state");
}

TEST(SafetySupervisorTest, StaleStateHoldsThenResumesOrDampsAfterHoldTime) {
  SafetyConfig c;
  c.hold_s = 1.0;
  SafetySupervisor s(c);
  s.Update(0.0, true, false, false);
  EXPECT_EQ(s.Update(1.0, true, true, false), SafetyMode::kHold);
  EXPECT_EQ(s.Update(1.5, true, false, false), SafetyMode::kRunning);  // state back: resume
  EXPECT_EQ(s.Update(2.0, true, true, false), SafetyMode::kHold);
  EXPECT_EQ(s.Update(3.0, true, true, false), SafetyMode::kHold);  // exactly hold_s: still hold
  EXPECT_EQ(s.Update(3.001, true, true, false), SafetyMode::kDamping);
  EXPECT_EQ(s.Update(4.0, true, false, false), SafetyMode::kDamping);  // latched
  s.RequestResume();
  EXPECT_EQ(s.Update(4.1, true, false, false), SafetyMode::kRunning);
}

TEST(SafetySupervisorTest, TiltDampsAndResumeNeedsAnUprightState) {
  SafetySupervisor s(SafetyConfig{});
  s.Update(0.0, true, false, false);
  EXPECT_EQ(s.Update(0.5, true, false, true), SafetyMode::kDamping);
  EXPECT_STREQ(s.transitions().back().reason, "tilt");
  s.RequestResume();
  EXPECT_EQ(s.Update(0.6, true, false, true), SafetyMode::kDamping);   // still tilted
  EXPECT_EQ(s.Update(0.7, true, false, false), SafetyMode::kDamping);  // the request was used up
  s.RequestResume();
  EXPECT_EQ(s.Update(0.8, true, false, false), SafetyMode::kRunning);
}

TEST(SafetySupervisorTest, DampAndStopCommands) {
  SafetySupervisor s(SafetyConfig{});
  s.Update(0.0, true, false, false);
  s.RequestDamp(0.2);
  EXPECT_EQ(s.mode(), SafetyMode::kDamping);
  s.RequestStop(0.3);
  EXPECT_EQ(s.mode(), SafetyMode::kStopped);
  s.RequestResume();
  EXPECT_EQ(s.Update(0.4, true, false, false), SafetyMode::kStopped);  // terminal
  s.RequestDamp(0.5);
  EXPECT_EQ(s.mode(), SafetyMode::kStopped);
  EXPECT_EQ(s.transition_count(), 3);
}

}  // namespace
}  // namespace wbmppi
