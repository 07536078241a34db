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
