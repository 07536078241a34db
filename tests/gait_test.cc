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

// The trot of a Go1-layout quadruped (four legs of three actuators in order FR, FL, RR, RL) with
// the lengths, stance height and home angles of `c`, as ResolveGait would give them for the Go1.
TrotGait Go1Trot(const GaitConfig& c) {
  GaitModel g;
  for (int leg = 0; leg < 4; ++leg) {
    TrotLeg l;
    for (int j = 0; j < kJointsPerLeg; ++j) {
      l.actuator[j] = kJointsPerLeg * leg + j;
      g.home.push_back(c.home[j]);
    }
    l.thigh_length = c.thigh_length;
    l.calf_length = c.calf_length;
    l.stance_height = c.stance_height;
    l.phase_offset = c.phase_offsets.empty() ? DefaultPhaseOffset(leg) : c.phase_offsets.at(leg);
    g.legs.push_back(l);
  }
  return TrotGait(c, g);
}

TEST(LegIkTest, OutOfReachIsProjected) {
  const auto q = LegIk(0.0, 1.0, 0.213, 0.213);
  const auto p = LegFk(q[0], q[1], 0.213, 0.213);
  EXPECT_NEAR(std::hypot(p[0], p[1]), 0.426, 1e-5);
  EXPECT_NEAR(p[0], 0.0, 1e-9);
}

TEST(TrotGaitTest, DiagonalPairsInPhaseAndHalfACycleApart) {
  TrotGait gait = Go1Trot(Go1Gait());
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
  TrotGait gait = Go1Trot(c);
  const int n = 60000;
  for (int leg = 0; leg < 4; ++leg) {
    int stance = 0;
    for (int i = 0; i < n; ++i) stance += gait.InStance(leg, 3 * c.cycle_s * i / n);
    EXPECT_NEAR(static_cast<double>(stance) / n, 0.7, 1e-3);
  }
}

TEST(TrotGaitTest, TouchdownIsHalfTheStanceStrideAheadOfTheHip) {
  GaitConfig c = Go1Gait();
  TrotGait gait = Go1Trot(c);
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
  TrotGait gait = Go1Trot(Go1Gait());
  const auto q = gait.Targets(0.123, 0.3);
  for (int leg = 0; leg < 4; ++leg) {
    const auto foot = gait.Foot(leg, 0.123, 0.3);
    const auto p = LegFk(q[3 * leg + 1], q[3 * leg + 2], 0.213, 0.213);
    EXPECT_NEAR(p[0], foot[0], 1e-12);
    EXPECT_NEAR(p[1], foot[1], 1e-12);
    EXPECT_EQ(q[3 * leg], 0.0);
  }
  const auto stand = gait.Stand();
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_EQ(stand[3 * leg + 1], 0.9);
    EXPECT_EQ(stand[3 * leg + 2], -1.8);
  }
  // At zero speed the trot is stepping in place: stance feet straight below the hip.
  EXPECT_NEAR(gait.Foot(FR, 0.1, 0.0)[0], 0.0, 1e-15);
}

TEST(TrotGaitTest, LevelFeetRotateTheFootReferenceIntoThePitchedTrunk) {
  GaitConfig c = Go1Gait();
  c.level_feet = true;
  TrotGait level = Go1Trot(c);
  TrotGait plain = Go1Trot(Go1Gait());
  const double pitch = -0.5;  // nose up
  const auto q = level.Targets(0.123, 0.3, nullptr, pitch);
  const auto q_plain = plain.Targets(0.123, 0.3, nullptr, pitch);  // pitch ignored when off
  EXPECT_EQ(q_plain, plain.Targets(0.123, 0.3));
  for (int leg = 0; leg < 4; ++leg) {
    // The root-frame foot (xb ahead, zb down) rotated back by the pitch is the level foot:
    // x = cos(p) xb - sin(p) zb, z = sin(p) xb + cos(p) zb.
    const auto b = LegFk(q[3 * leg + 1], q[3 * leg + 2], 0.213, 0.213);
    const auto foot = level.Foot(leg, 0.123, 0.3);
    EXPECT_NEAR(std::cos(pitch) * b[0] - std::sin(pitch) * b[1], foot[0], 1e-12);
    EXPECT_NEAR(std::sin(pitch) * b[0] + std::cos(pitch) * b[1], foot[1], 1e-12);
  }
  // With zero pitch level feet change nothing.
  EXPECT_EQ(level.Targets(0.123, 0.3, nullptr, 0.0), plain.Targets(0.123, 0.3));
}

TEST(LegIkTest, ForwardBendingKneeMirrorsTheKneeAndReachesTheSameFoot) {
  // A knee bending forwards (the rear legs of many larger quadrupeds): calf > 0, same foot.
  for (double x = -0.15; x <= 0.15; x += 0.05)
    for (double z = 0.2; z <= 0.5; z += 0.05) {
      const auto back = LegIk(x, z, 0.3, 0.33, -1);
      const auto fwd = LegIk(x, z, 0.3, 0.33, +1);
      EXPECT_LT(back[1], 0.0);
      EXPECT_GT(fwd[1], 0.0);
      EXPECT_NEAR(fwd[1], -back[1], 1e-12);  // the same bend, the other way
      const auto p = LegFk(fwd[0], fwd[1], 0.3, 0.33);
      EXPECT_NEAR(p[0], x, 1e-12);
      EXPECT_NEAR(p[1], z, 1e-12);
    }
}

// Any number of legs: default phase offsets alternate along left/right pairs (a tripod gait for
// six legs: legs 0, 3, 4 together, half a cycle from 1, 2, 5); each leg's own geometry, knee
// direction and axis signs reach its own foot; joints outside the legs hold the standing pose.
TEST(TrotGaitTest, SixLegsWithTheirOwnGeometryAndAnExtraJoint) {
  GaitModel g;
  g.home.assign(6 * 3 + 1, 0.0);
  g.home[18] = 0.7;  // e.g. a waist joint, in no leg
  for (int leg = 0; leg < 6; ++leg) {
    TrotLeg l;
    for (int j = 0; j < 3; ++j) l.actuator[j] = 3 * leg + j;
    l.thigh_length = 0.2 + 0.01 * leg;
    l.calf_length = 0.25;
    l.stance_height = 0.3;
    l.knee = leg >= 4 ? 1.0 : -1.0;
    l.axis_sign = {leg % 2 ? -1.0 : 1.0, 1.0};
    l.phase_offset = DefaultPhaseOffset(leg);
    g.home[3 * leg + 1] = 0.5;
    g.legs.push_back(l);
  }
  GaitConfig timing;
  TrotGait gait(timing, g);
  EXPECT_EQ(gait.legs(), 6);
  for (double t = 0; t < 1.0; t += 0.031) {
    EXPECT_DOUBLE_EQ(gait.Phase(0, t), gait.Phase(3, t));
    EXPECT_DOUBLE_EQ(gait.Phase(0, t), gait.Phase(4, t));
    EXPECT_DOUBLE_EQ(gait.Phase(1, t), gait.Phase(2, t));
    EXPECT_DOUBLE_EQ(gait.Phase(1, t), gait.Phase(5, t));
    EXPECT_NEAR(std::fmod(gait.Phase(1, t) - gait.Phase(0, t) + 1.0, 1.0), 0.5, 1e-9);
  }
  const auto q = gait.Targets(0.17, 0.3);
  for (int leg = 0; leg < 6; ++leg) {
    const TrotLeg& l = gait.leg(leg);
    const double thigh = l.axis_sign[0] * q[3 * leg + 1], calf = l.axis_sign[1] * q[3 * leg + 2];
    EXPECT_EQ(calf > 0, leg >= 4) << leg;
    const auto p = LegFk(thigh, calf, l.thigh_length, l.calf_length);
    const auto foot = gait.Foot(leg, 0.17, 0.3);
    EXPECT_NEAR(p[0], foot[0], 1e-12);
    EXPECT_NEAR(p[1], foot[1], 1e-12);
    EXPECT_EQ(q[3 * leg], 0.0);  // abduction holds home
  }
  EXPECT_EQ(q[18], 0.7);
  EXPECT_EQ(gait.Stand()[18], 0.7);
  EXPECT_EQ(gait.Stand()[1], 0.5);
  for (int i = 19; i < kMaxJoints; ++i) EXPECT_EQ(q[i], 0.0);
}

}  // namespace
}  // namespace wbmppi
