#include "wbmppi/task/gait.h"

#include <gtest/gtest.h>

#include <cmath>

namespace wbmppi {
namespace {

constexpr int FR = 0, FL = 1, RR = 2, RL = 3;

TEST(LegIkTest, HomePoseAndRoundTrip) {
  // Foot straight below the thigh joint at 2 * 0.213 * cos(0.9): the home pose (0.9, -1.8).
  const auto home = LegIk(0.0, 2 * 0.213 * std::cos(0.9), 0.213, 0.213);
  EXPECT_NEAR(home[0], 0.9, 1e-12);
  EXPECT_NEAR(home[1], -1.8, 1e-12);
  for (double x = -0.15; x <= 0.15; x += 0.03)
    for (double z = 0.15; z <= 0.38; z += 0.02) {
      const auto q = LegIk(x, z, 0.213, 0.213);
      EXPECT_LT(q[1], 0.0);  // knee bends backwards
      const auto p = LegFk(q[0], q[1], 0.213, 0.213);
      EXPECT_NEAR(p[0], x, 1e-12);
      EXPECT_NEAR(p[1], z, 1e-12);
    }
}

// A resolved gait with the Go1's numbers (models/go1: 0.213 m links, home 0, 0.9, -1.8 rad).
GaitConfig Go1Gait() {
  GaitConfig c;
  c.thigh_length = 0.213;
  c.calf_length = 0.213;
  c.stance_height = 0.2648;
  c.home = {0.0, 0.9, -1.8};
  return c;
}

TEST(LegIkTest, OutOfReachIsProjected) {
  const auto q = LegIk(0.0, 1.0, 0.213, 0.213);
  const auto p = LegFk(q[0], q[1], 0.213, 0.213);
  EXPECT_NEAR(std::hypot(p[0], p[1]), 0.426, 1e-5);
  EXPECT_NEAR(p[0], 0.0, 1e-9);
}

TEST(TrotGaitTest, DiagonalPairsInPhaseAndHalfACycleApart) {
  TrotGait gait{Go1Gait()};
  for (double t = 0; t < 2.0; t += 0.0137) {
    EXPECT_DOUBLE_EQ(gait.Phase(FR, t), gait.Phase(RL, t));
    EXPECT_DOUBLE_EQ(gait.Phase(FL, t), gait.Phase(RR, t));
    const double d = std::fmod(gait.Phase(FL, t) - gait.Phase(FR, t) + 1.0, 1.0);
    EXPECT_NEAR(d, 0.5, 1e-9);
  }
}

TEST(TrotGaitTest, DutyFactorIsTheStanceFraction) {
  GaitConfig c = Go1Gait();
  c.duty = 0.7;
  c.cycle_s = 0.6;
  TrotGait gait(c);
  const int n = 60000;
  for (int leg = 0; leg < kLegs; ++leg) {
    int stance = 0;
    for (int i = 0; i < n; ++i) stance += gait.InStance(leg, 3 * c.cycle_s * i / n);
    EXPECT_NEAR(static_cast<double>(stance) / n, 0.7, 1e-3);
  }
}

TEST(TrotGaitTest, TouchdownIsHalfTheStanceStrideAheadOfTheHip) {
  GaitConfig c = Go1Gait();
  TrotGait gait(c);
  const double v = 0.4;
  const double half = v * c.duty * c.cycle_s / 2;  // Raibert: v T_stance / 2
  // FR touches down at phase 0 (t = 0) and lifts off at phase = duty.
  EXPECT_NEAR(gait.Foot(FR, 0.0, v)[0], half, 1e-12);
  EXPECT_NEAR(gait.Foot(FR, c.duty * c.cycle_s - 1e-9, v)[0], -half, 1e-6);
  // In stance the foot moves back at -v relative to the hip, at the stance depth.
  const double t1 = 0.1, t2 = 0.2;
  const auto a = gait.Foot(FR, t1, v), b = gait.Foot(FR, t2, v);
  EXPECT_NEAR((b[0] - a[0]) / (t2 - t1), -v, 1e-9);
  EXPECT_DOUBLE_EQ(a[1], c.stance_height);
  // Swing apex mid-swing at swing_height above the stance depth.
  const double mid_swing = (c.duty + 0.5 * (1 - c.duty)) * c.cycle_s;
  EXPECT_NEAR(gait.Foot(FR, mid_swing, v)[1], c.stance_height - c.swing_height, 1e-9);
  EXPECT_NEAR(gait.Foot(FR, mid_swing, v)[0], 0.0, 1e-9);
}

TEST(TrotGaitTest, TargetsAreTheIkOfTheFeetAndStandIsHome) {
  TrotGait gait{Go1Gait()};
  const auto q = gait.Targets(0.123, 0.3);
  for (int leg = 0; leg < kLegs; ++leg) {
    const auto foot = gait.Foot(leg, 0.123, 0.3);
    const auto p = LegFk(q[3 * leg + 1], q[3 * leg + 2], 0.213, 0.213);
    EXPECT_NEAR(p[0], foot[0], 1e-12);
    EXPECT_NEAR(p[1], foot[1], 1e-12);
    EXPECT_EQ(q[3 * leg], 0.0);
  }
  const auto stand = gait.Stand();
  for (int leg = 0; leg < kLegs; ++leg) {
    EXPECT_EQ(stand[3 * leg + 1], 0.9);
    EXPECT_EQ(stand[3 * leg + 2], -1.8);
  }
  // At zero speed the trot is stepping in place: stance feet straight below the hip.
  EXPECT_NEAR(gait.Foot(FR, 0.1, 0.0)[0], 0.0, 1e-15);
}

TEST(TrotGaitTest, LevelFeetRotateTheFootReferenceIntoThePitchedTrunk) {
  GaitConfig c = Go1Gait();
  c.level_feet = true;
  TrotGait level(c);
  TrotGait plain{Go1Gait()};
  const double pitch = -0.5;  // nose up
  const auto q = level.Targets(0.123, 0.3, nullptr, pitch);
  const auto q_plain = plain.Targets(0.123, 0.3, nullptr, pitch);  // pitch ignored when off
  EXPECT_EQ(q_plain, plain.Targets(0.123, 0.3));
  for (int leg = 0; leg < kLegs; ++leg) {
    // The trunk-frame foot (xb ahead, zb down) rotated back by the pitch is the level foot:
    // x = cos(p) xb - sin(p) zb, z = sin(p) xb + cos(p) zb.
    const auto b = LegFk(q[3 * leg + 1], q[3 * leg + 2], 0.213, 0.213);
    const auto foot = level.Foot(leg, 0.123, 0.3);
    EXPECT_NEAR(std::cos(pitch) * b[0] - std::sin(pitch) * b[1], foot[0], 1e-12);
    EXPECT_NEAR(std::sin(pitch) * b[0] + std::cos(pitch) * b[1], foot[1], 1e-12);
  }
  // With zero pitch level feet change nothing.
  EXPECT_EQ(level.Targets(0.123, 0.3, nullptr, 0.0), plain.Targets(0.123, 0.3));
}

}  // namespace
}  // namespace wbmppi
