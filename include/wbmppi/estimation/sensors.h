#pragma once
/// @file
/// Simulated robot sensors read off the plant: mocap, IMU, joint encoders, foot contact.

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <vector>

#include "wbmppi/config/fields.h"
#include "wbmppi/planner/noise.h"
#include "wbmppi/robot/robot_description.h"

namespace wbmppi {

struct SensorConfig {
  std::uint64_t seed = 7;                ///< noise seed (independent of the planner's)
  double mocap_rate_hz = 100;            ///< motion capture rate
  double mocap_position_noise = 0.0005;  ///< std [m]
  double mocap_attitude_noise = 0.002;   ///< std per axis [rad]
  double mocap_latency_s = 0.0;          ///< age of a mocap sample when it arrives [s]
  double mocap_dropout_start_s = -1;     ///< mocap silent from this time... (< 0: never)
  double mocap_dropout_s = 0.5;          ///< ...for this long [s]
  double gyro_noise = 0.005;             ///< std [rad/s]
  std::vector<double> gyro_bias = {0.01, -0.008, 0.005};  ///< constant bias [rad/s]
  double accel_noise = 0.05;                              ///< std [m/s^2]
  std::vector<double> accel_bias = {0.0, 0.0, 0.0};       ///< constant bias [m/s^2] (not estimated)
  double encoder_noise = 1e-4;                            ///< joint angle std [rad]
  double encoder_velocity_noise = 0.02;                   ///< joint velocity std [rad/s]
  double encoder_resolution = 0.0;  ///< joint angle quantisation step [rad] (0 = none)
};

template <class V>
void Visit(V& v, SensorConfig& c) {
  v.UInt64("seed", c.seed);
  v.Double("mocap_rate_hz", c.mocap_rate_hz, 1.0, 10000.0);
  v.Double("mocap_position_noise", c.mocap_position_noise, 0.0, 1.0);
  v.Double("mocap_attitude_noise", c.mocap_attitude_noise, 0.0, 1.0);
  v.Double("mocap_latency_s", c.mocap_latency_s, 0.0, 0.1);
  v.Double("mocap_dropout_start_s", c.mocap_dropout_start_s, -1.0, 1e6);
  v.Double("mocap_dropout_s", c.mocap_dropout_s, 0.0, 1e6);
  v.Double("gyro_noise", c.gyro_noise, 0.0, 10.0);
  v.Doubles("gyro_bias", c.gyro_bias, 3, 3, -1.0, 1.0);
  v.Double("accel_noise", c.accel_noise, 0.0, 100.0);
  v.Doubles("accel_bias", c.accel_bias, 3, 3, -10.0, 10.0);
  v.Double("encoder_noise", c.encoder_noise, 0.0, 1.0);
  v.Double("encoder_velocity_noise", c.encoder_velocity_noise, 0.0, 100.0);
  v.Double("encoder_resolution", c.encoder_resolution, 0.0, 0.1);
}

/// One sensor sample at plant rate. Mocap fields are valid only when `mocap` is true.
struct SensorSample {
  double time = 0;
  bool mocap = false;
  std::array<double, 3> mocap_position{};
  std::array<double, 4> mocap_quat{1, 0, 0, 0};
  std::array<double, 3> box_position{};      ///< box mocap (box scenes)
  std::array<double, 3> gyro{};              ///< body frame [rad/s]
  std::array<double, 3> accel{};             ///< specific force, body frame [m/s^2]
  std::array<double, kMaxJoints> q{}, qd{};  ///< joint encoders, actuator order (robot.joints())
  std::array<bool, kMaxFeet> contact{};      ///< foot contact, leg order (robot.feet())
};

/// Reads the plant's true state into noisy sensor samples. Call once per plant step.
/// Allocation-free after construction.
class SimulatedSensors {
 public:
  SimulatedSensors(const mjModel* plant, const SensorConfig& config, const RobotDescription& robot);
  void Sample(const mjModel* m, const mjData* d, SensorSample* out);

 private:
  static constexpr int kHistory = 64;  // plant steps of pose history for mocap latency
  SensorConfig config_;
  NoiseStream noise_;
  RobotDescription layout_;
  std::array<double, 3> last_velocity_{};
  bool have_last_ = false;
  double next_mocap_ = 0;
  std::array<std::array<double, 10>, kHistory> history_{};  // p, q, box p
  long steps_ = 0;
};

}  // namespace wbmppi
