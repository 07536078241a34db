#pragma once
/// @file
/// The estimator in a simulated loop: sensors read off the plant after every plant step, the EKF
/// updated, its estimate for the planner, and the estimation errors against the plant's truth.

#include <mujoco/mujoco.h>

#include <vector>

#include "wbmppi/estimation/sensors.h"
#include "wbmppi/estimation/state_estimator.h"
#include "wbmppi/eval/run_summary.h"
#include "wbmppi/plant/state_map.h"

namespace wbmppi {

/// Used by the plant side of the synchronous and the real-time loop (one thread). Allocation-free
/// after construction.
class EstimationLoop {
 public:
  /// @param plant the plant model and its robot (sensors, truth). @param planner the planner model
  /// and its robot: the estimator's model, as on the robot (bridge/controller_node.h), and the
  /// estimate's layout. @param to_planner the plant's layout to the planner's, for the initial
  /// state, which the estimator starts from. Throws ConfigError.
  EstimationLoop(const mjModel* plant, const RobotDescription& plant_robot, const mjModel* planner,
                 const RobotDescription& planner_robot, const StateMap& to_planner,
                 const EstimatorConfig& config, const mjData* initial);

  /// After a plant step: sample the sensors, update the EKF, accumulate the errors against `truth`.
  void AfterStep(const mjModel* plant, const mjData* truth);

  /// The newest estimate (planner-model layout: nq and nv values; a box from the mocap sensor).
  const double* qpos() const { return qpos_.data(); }
  const double* qvel() const { return qvel_.data(); }
  /// The estimate's root x y z, qw qx qy qz, vx vy vz (the log's est_* columns).
  void RootState(double* out10) const;

  EstimationStats Stats() const;

 private:
  void AddErrors(const mjData* truth);

  SimulatedSensors sensors_;
  StateEstimator estimator_;
  RobotDescription layout_;        ///< the planner model's robot (the estimate)
  RobotDescription truth_layout_;  ///< the plant model's robot
  SensorSample sample_;
  std::vector<double> qpos_, qvel_;
  double sum_p_ = 0, sum_v_ = 0, sum_w_ = 0, sum_a_ = 0, sum_q_ = 0, max_p_ = 0;
  double sum_object_p_ = 0, sum_object_v_ = 0, sum_object_w_ = 0;
  long n_ = 0;
};

}  // namespace wbmppi
