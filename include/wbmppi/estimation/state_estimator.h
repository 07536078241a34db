#pragma once
/// @file
/// Full-state estimator: an error-state EKF on root position, velocity, attitude and gyro bias,
/// fusing IMU propagation, leg-kinematics body velocity from stance feet and mocap pose (paper
/// section III-C).

#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <array>
#include <vector>

#include "wbmppi/config/fields.h"
#include "wbmppi/estimation/sensors.h"
#include "wbmppi/robot/mujoco_handles.h"
#include "wbmppi/robot/robot_description.h"

namespace wbmppi {

struct EstimatorConfig {
  bool enabled = false;                 ///< plan from the estimate instead of the true state
  double accel_noise = 0.5;             ///< process noise on velocity [m/s^2 / sqrt(Hz)]
  double gyro_noise = 0.02;             ///< process noise on attitude [rad/s / sqrt(Hz)]
  double bias_walk = 1e-3;              ///< gyro bias random walk [rad/s^2 / sqrt(Hz)]
  double mocap_position_noise = 0.002;  ///< measurement std [m]
  double mocap_attitude_noise = 0.005;  ///< measurement std [rad]
  double leg_velocity_noise = 0.1;      ///< std of the leg-kinematics body velocity [m/s]
  double gate_chi2 = 40.0;              ///< innovations with a larger Mahalanobis^2 are rejected
  /// After this many consecutive gated-out mocap samples (which agree with each other, e.g. after a
  /// dropout during which the estimate drifted) the pose is re-anchored to mocap.
  int mocap_reset_after = 5;
  SensorConfig sensors;
};

template <class V>
void Visit(V& v, EstimatorConfig& c) {
  v.Bool("enabled", c.enabled);
  v.Double("accel_noise", c.accel_noise, 1e-6, 100.0);
  v.Double("gyro_noise", c.gyro_noise, 1e-6, 10.0);
  v.Double("bias_walk", c.bias_walk, 1e-9, 1.0);
  v.Double("mocap_position_noise", c.mocap_position_noise, 1e-6, 1.0);
  v.Double("mocap_attitude_noise", c.mocap_attitude_noise, 1e-6, 1.0);
  v.Double("leg_velocity_noise", c.leg_velocity_noise, 1e-4, 10.0);
  v.Double("gate_chi2", c.gate_chi2, 1.0, 1e9);
  v.Int("mocap_reset_after", c.mocap_reset_after, 1, 1000000);
  v.Struct("sensors", c.sensors);
}

/// The radius [m] of a free object that is one sphere centred on its body (a ball), else 0. Its
/// mocap gives its position only; the estimate gives it the spin of rolling without slipping.
double RollingSphereRadius(const mjModel* m, const RobotDescription& robot);

/// Runs at the sensor rate (Update once per plant step). Joint angles and velocities come straight
/// from the encoders, angular velocity from the bias-corrected gyro, the object's position from
/// its mocap (velocity by differencing; a ball's spin that of rolling, RollingSphereRadius).
/// Allocation-free after construction (fixed-size Eigen).
class StateEstimator {
 public:
  using Vec3 = Eigen::Vector3d;
  /// Error state: position, velocity, attitude, gyro bias (3 each).
  static constexpr int kErrorDim = 12;
  using ErrorMatrix = Eigen::Matrix<double, kErrorDim, kErrorDim>;

  /// @param model a model with the robot's layout (the planner model): used for leg kinematics.
  StateEstimator(const mjModel* model, const EstimatorConfig& config,
                 const RobotDescription& robot);

  /// Initialises the nominal state from a pose (qpos layout of `model`), zero velocity.
  void Reset(const double* qpos);

  /// One estimator step: IMU propagation over dt [s], then leg-velocity and (if present) mocap
  /// updates.
  void Update(const SensorSample& s, double dt);

  /// The estimate as qpos / qvel of the model's layout.
  void State(double* qpos, double* qvel) const;

  const Vec3& position() const { return p_; }
  const Vec3& velocity() const { return v_; }
  const Eigen::Quaterniond& attitude() const { return q_; }
  const Vec3& gyro_bias() const { return b_; }
  const ErrorMatrix& covariance() const { return P_; }
  long rejected() const { return rejected_; }
  /// Number of times the pose was re-anchored to mocap.

  /// Kalman update with measurement z, prediction h, Jacobian H (m x kErrorDim) and noise std;
  /// gated. Returns false (and counts a rejection) for non-finite or gated-out measurements.
  template <int M>
  bool Correct(const Eigen::Matrix<double, M, 1>& innovation,
               const Eigen::Matrix<double, M, kErrorDim>& H, double noise_std);

 private:
  void Inject(const Eigen::Matrix<double, kErrorDim, 1>& dx);
  bool LegVelocity(const SensorSample& s, Vec3* v_body);

  EstimatorConfig config_;
  ModelPtr model_;
  DataPtr scratch_;  // leg kinematics with the root at the origin
  RobotDescription layout_;
  std::vector<double> jac_;  // 3 x nv
  Vec3 p_ = Vec3::Zero(), v_ = Vec3::Zero(), b_ = Vec3::Zero(), omega_ = Vec3::Zero();
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  ErrorMatrix P_ = ErrorMatrix::Identity() * 1e-2;
  std::array<double, kMaxJoints> q_joint_{}, qd_joint_{};
  Vec3 box_p_ = Vec3::Zero(), box_v_ = Vec3::Zero();
  double box_time_ = -1;
  double object_radius_ = 0;  // RollingSphereRadius of the object (0: not a sphere)
  long rejected_ = 0;
  int mocap_rejected_in_row_ = 0;
  Vec3 last_rejected_p_ = Vec3::Zero();
};

}  // namespace wbmppi
