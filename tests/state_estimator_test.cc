#include "wbmppi/estimation/state_estimator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "alloc_counter.h"
#include "wbmppi/estimation/sensors.h"
#include "wbmppi/plant/mujoco_model.h"

namespace wbmppi {
namespace {

// The Go1's robot description: its config section is empty (every field derived from the model).
RobotDescription Robot(const mjModel* m) {
  return RobotDescription::FromModel(m, RobotConfig{}, "test");
}

ModelPtr Go1(const char* file = "flat_planner.xml") {
  return LoadModel(std::string(WBMPPI_SOURCE_DIR) + "/models/go1/" + file, "model");
}

// A robot standing still at the home pose with all feet down, seen through the simulated sensors of
// a static plant (no stepping, so the truth is constant).
struct StandingFixture {
  ModelPtr plant = Go1("flat_plant.xml");
  ModelPtr model = Go1();
  DataPtr d{mj_makeData(plant.get())};
  EstimatorConfig config;
  StandingFixture() {
    mj_resetDataKeyframe(plant.get(), d.get(), 0);
    for (int i = 0; i < 500; ++i) mj_step(plant.get(), d.get());  // settle
  }
};

TEST(StateEstimatorTest, StaticRobotConvergesToTheTruthAndLearnsTheGyroBias) {
  StandingFixture f;
  SimulatedSensors sensors(f.plant.get(), f.config.sensors, Robot(f.plant.get()));
  StateEstimator est(f.model.get(), f.config, Robot(f.model.get()));
  std::vector<double> q0(f.d->qpos, f.d->qpos + f.plant->nq);
  q0[0] += 0.05;  // start 5 cm off
  est.Reset(q0.data());
  SensorSample s;
  for (int i = 0; i < 5000; ++i) {  // 10 s at 500 Hz, the plant kept at rest by its PD
    mj_step(f.plant.get(), f.d.get());
    sensors.Sample(f.plant.get(), f.d.get(), &s);
    est.Update(s, f.plant->opt.timestep);
  }
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(est.position()[i], f.d->qpos[i], 0.002);
  EXPECT_LT(est.velocity().norm(), 0.02);
  const auto& bias = f.config.sensors.gyro_bias;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(est.gyro_bias()[i], bias[i], 0.004);
  EXPECT_EQ(est.rejected(), 0);
}

// Synthetic constant-velocity motion: the root moves at 0.5 m/s in x with no foot in contact, so
// the velocity must come from the mocap positions and the IMU alone.
TEST(StateEstimatorTest, TracksAConstantVelocityTrajectoryFromMocap) {
  ModelPtr m = Go1();
  EstimatorConfig c;
  StateEstimator est(m.get(), c, Robot(m.get()));
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  est.Reset(d->qpos);
  SensorSample s;
  for (int i = 0; i < 12; ++i) s.q[i] = d->qpos[7 + i];
  s.contact = {false, false, false, false};
  const double dt = 0.002, v = 0.5;
  for (int k = 0; k < 1500; ++k) {
    s.time = k * dt;
    s.gyro = {0, 0, 0};
    s.accel = {0, 0, 9.81};  // no acceleration: the accelerometer reads gravity's reaction
    s.mocap = k % 5 == 0;
    s.mocap_position = {v * s.time, 0, 0.27};
    s.mocap_quat = {1, 0, 0, 0};
    est.Update(s, dt);
  }
  EXPECT_NEAR(est.velocity().x(), v, 0.02);
  EXPECT_NEAR(est.position().x(), v * 1499 * dt, 0.005);
}

// A ball rolling away from the standing robot, seen by the mocap (its position only): the estimate
// gives it the spin of rolling without slipping, so its contact point is at rest (exactly, by
// construction) and its spin follows the plant's, where a zero spin would be off by |v| / r.
TEST(StateEstimatorTest, ABallsSpinIsThatOfRollingWithoutSlipping) {
  ModelPtr plant = Go1("ball_plant.xml");
  ModelPtr model = Go1("ball_planner.xml");
  const RobotDescription plant_robot = RobotDescription::FromModel(plant.get(), {}, "test", "ball");
  const RobotDescription robot = RobotDescription::FromModel(model.get(), {}, "test", "ball");
  const double r = RollingSphereRadius(model.get(), robot);
  ASSERT_DOUBLE_EQ(r, 0.1);  // models/go1/ball_world.xml's ball
  EXPECT_EQ(RollingSphereRadius(
                Go1("box_push_planner.xml").get(),
                RobotDescription::FromModel(Go1("box_push_planner.xml").get(), {}, "test", "box")),
            0.0);  // a box is not a rolling sphere

  DataPtr d(mj_makeData(plant.get()));
  mj_resetDataKeyframe(plant.get(), d.get(), 0);
  const int bq = plant_robot.object_qpos, bv = plant_robot.object_dof;
  const double v0[2] = {1.2,
                        -0.6};  // rolling: spin (-vy, vx, 0) / r (the body frame is the world's)
  d->qvel[bv] = v0[0];
  d->qvel[bv + 1] = v0[1];
  d->qvel[bv + 3] = -v0[1] / r;
  d->qvel[bv + 4] = v0[0] / r;
  EstimatorConfig config;
  SimulatedSensors sensors(plant.get(), config.sensors, plant_robot);
  StateEstimator est(model.get(), config, robot);
  est.Reset(d->qpos);
  std::vector<double> qpos(model->nq), qvel(model->nv);
  SensorSample s;
  double spin_error2 = 0, spin2 = 0;
  int n = 0;
  // 0.6 s at 500 Hz: the ball's rolling friction (1.4 m/s^2) leaves it ~0.5 m/s.
  for (int k = 0; k < 300; ++k) {
    mj_step(plant.get(), d.get());
    sensors.Sample(plant.get(), d.get(), &s);
    est.Update(s, plant->opt.timestep);
    est.State(qpos.data(), qvel.data());
    const double* q = qpos.data() + robot.object_qpos;
    const double* v = qvel.data() + robot.object_dof;
    double w[3], wt[3];
    mju_rotVecQuat(w, v + 3, q + 3);  // body frame -> world
    mju_rotVecQuat(wt, d->qvel + bv + 3, d->qpos + bq + 3);
    // Contact point velocity v + w x (-r z): zero in x and y.
    EXPECT_NEAR(v[0] - w[1] * r, 0, 1e-12);
    EXPECT_NEAR(v[1] + w[0] * r, 0, 1e-12);
    if (k < 100) continue;  // the velocity filter settled
    for (int i = 0; i < 2; ++i) {
      spin_error2 += std::pow(w[i] - wt[i], 2);
      spin2 += wt[i] * wt[i];
    }
    ++n;
  }
  ASSERT_GT(std::sqrt(spin2 / n), 5.0);  // rolling throughout: |v| / r > 0.5 m/s / 0.1 m
  // The error is the velocity's (mocap differencing, ~0.07 m/s with its 2 mm noise) over r:
  // well under a quarter of the spin itself.
  EXPECT_LT(std::sqrt(spin_error2 / n), 0.25 * std::sqrt(spin2 / n));
}

TEST(StateEstimatorTest, CovarianceStaysSymmetricPositiveDefinite) {
  StandingFixture f;
  SimulatedSensors sensors(f.plant.get(), f.config.sensors, Robot(f.plant.get()));
  StateEstimator est(f.model.get(), f.config, Robot(f.model.get()));
  est.Reset(f.d->qpos);
  SensorSample s;
  for (int i = 0; i < 1000; ++i) {
    mj_step(f.plant.get(), f.d.get());
    sensors.Sample(f.plant.get(), f.d.get(), &s);
    est.Update(s, f.plant->opt.timestep);
    if (i % 100 != 0) continue;
    const auto& P = est.covariance();
    EXPECT_LT((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-12);
    Eigen::SelfAdjointEigenSolver<StateEstimator::ErrorMatrix> eig(P);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  }
}

TEST(StateEstimatorTest, RejectsNonFiniteAndInconsistentMeasurementsAndNeverAllocates) {
  StandingFixture f;
  SimulatedSensors sensors(f.plant.get(), f.config.sensors, Robot(f.plant.get()));
  StateEstimator est(f.model.get(), f.config, Robot(f.model.get()));
  est.Reset(f.d->qpos);
  SensorSample s;
  for (int i = 0; i < 200; ++i) {
    sensors.Sample(f.plant.get(), f.d.get(), &s);
    est.Update(s, f.plant->opt.timestep);
  }
  const long before = est.rejected();
  const auto p_before = est.position();
  testing::AllocationCounter counter;
  // A mocap sample 1 m off (a marker swap) is gated out; NaN in the IMU and mocap is never fused.
  sensors.Sample(f.plant.get(), f.d.get(), &s);
  s.mocap = true;
  s.mocap_position[0] += 1.0;
  est.Update(s, f.plant->opt.timestep);
  EXPECT_EQ(est.rejected(), before + 1);
  sensors.Sample(f.plant.get(), f.d.get(), &s);
  s.mocap = true;
  s.mocap_position[1] = NAN;
  s.gyro[0] = NAN;
  est.Update(s, f.plant->opt.timestep);
  EXPECT_EQ(est.rejected(), before + 3);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(est.position().allFinite());
  EXPECT_LT((est.position() - p_before).norm(), 0.01);
}

}  // namespace
}  // namespace wbmppi
