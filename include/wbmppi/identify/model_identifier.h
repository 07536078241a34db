#pragma once
/// @file
/// Online model identification (identify.*): payload (and where it sits), gain scale, floor
/// friction and actuation delay fitted to the measured state stream by recursive least squares on
/// the model's own finite differences (a Gauss-Newton filter). Every window the model predicts
/// the velocities at the window's end from the measured state at its start under the commands
/// that were sent, at the estimate and with each parameter nudged; the prediction error and
/// those sensitivities update the estimate and its information, which forgets towards the prior.
/// Reading an estimator's states, each window is also marginalised over the start state's errors
/// (errors in variables; docs/IDENTIFICATION.md).

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <vector>

#include "wbmppi/identify/identify_config.h"
#include "wbmppi/identify/parameter_writer.h"
#include "wbmppi/plant/mujoco_model.h"

namespace wbmppi {

class ThreadPool;

/// The estimate, per parameter in IdentifiedParameter order.
struct IdentifyEstimate {
  bool estimated[kIdentifiedParameters] = {};    ///< identify.<parameter> is on
  bool identified[kIdentifiedParameters] = {};   ///< std below identified_ratio x the prior's
  double mean[kIdentifiedParameters] = {};       ///< the estimate (the nominal value when off)
  double std[kIdentifiedParameters] = {};        ///< its std (marginal, correlations included)
  double prior_std[kIdentifiedParameters] = {};  ///< the prior range's std, range / sqrt(12)
  /// The value to plan with: the estimate where it is identified, planned with as
  /// IdentifyConfig::Plans says and more than identify.plan_min_deviation_std stds from the
  /// nominal value; else the nominal: payload 0, gain scale 1, the model's floor friction, delay 0.
  double planned[kIdentifiedParameters] = {};
  long windows = 0;  ///< windows fitted so far
};

/// What the planner's model takes (ParameterWriter::Write's values and apply flags): passed as
/// one value between threads.
struct PlannedParameters {
  std::array<double, kIdentifiedParameters> value{};
  std::array<bool, kIdentifiedParameters> apply{};
};

class ModelIdentifier {
 public:
  /// @param model the model predicted with (copied; its parameters are the nominal ones and the
  /// estimate's start), in the layout of the states Step() is given; its timestep is the plant
  /// step. @param root_body carries the payload. @param initial_ctrl the command in force before
  /// the first Step (nu). @param reads_estimate the states Step() is given are an estimator's
  /// (not the plant's truth): each window is then marginalised over the start state's errors
  /// (identify.estimate_*_std). Throws ConfigError when no parameter is estimated or the model
  /// cannot take one.
  ModelIdentifier(const mjModel* model, int root_body, const IdentifyConfig& config,
                  const double* initial_ctrl, bool reads_estimate = false);
  ~ModelIdentifier();
  ModelIdentifier(const ModelIdentifier&) = delete;
  ModelIdentifier& operator=(const ModelIdentifier&) = delete;

  /// Starts a window at the measured state (qpos: nq, qvel: nv) at `time` [s].
  void Reset(const double* qpos, const double* qvel, double time);
  /// After each plant step: the command sent for that step (nu, before any actuation delay) and
  /// the measured state it led to. Every identify.window_steps calls the estimate is updated, and
  /// it returns true every identify.update_windows windows (time to plan on the estimate).
  /// Allocation-free.
  bool Step(const double* sent_ctrl, const double* qpos, const double* qvel, double time);

  const IdentifyEstimate& estimate() const { return estimate_; }
  /// Which of estimate().planned differ from the nominal model (ParameterWriter::Write's apply).
  const bool* planned_mask() const { return planned_mask_; }
  /// Parameter p's nominal value: no payload, gain scale 1, the model's floor friction (-1 for a
  /// model without ground geoms), no delay.
  double nominal(int p) const { return nominal_[p]; }
  /// estimate().planned and planned_mask() as one value.
  PlannedParameters planned() const;

 private:
  void Fit();  // one window: rollouts, Gauss-Newton step, information update
  // Rolls slot s (its parameters written) over the window from (qpos, qvel) into `qvel_out`
  // (nv); the delay [s].
  void Predict(int slot, double delay, const double* qpos, const double* qvel, double* qvel_out);
  // The start state with start-state error i (root height, roll, pitch, vx, vy, vz) of size
  // nuisance_std_[i], into nuisance_qpos_ / nuisance_qvel_ row i.
  void PerturbStart(int i);
  void UpdateEstimate();

  // Errors in variables: the start-state errors marginalised (reads_estimate): root height, roll,
  // pitch and linear velocity.
  static constexpr int kNuisance = 6;

  IdentifyConfig config_;
  int nq_, nv_, nu_;
  int root_qpos_ = 0, root_dof_ = 0;  // the root's free joint
  double nuisance_std_[kNuisance] = {};
  bool nuisance_ = false;                              // any nuisance_std_ > 0
  std::vector<double> nuisance_predicted_;             // kNuisance x nv
  std::vector<double> nuisance_qpos_, nuisance_qvel_;  // kNuisance x nq, x nv
  double dt_;
  int ring_;                      // sent commands kept: the window, the longest delay and one more
  std::vector<ModelPtr> models_;  // the estimate, then each parameter nudged
  std::vector<DataPtr> data_;
  std::unique_ptr<ParameterWriter> writer_;
  std::unique_ptr<ThreadPool> pool_;
  double theta_[kIdentifiedParameters] = {};
  double nudged_[1 + kIdentifiedParameters][kIdentifiedParameters] = {};
  double step_[kIdentifiedParameters] = {};  // each nudge's signed size
  double information_[kIdentifiedParameters * kIdentifiedParameters] = {};  // row-major
  double information_vector_[kIdentifiedParameters] = {};
  double prior_information_[kIdentifiedParameters] = {};
  double prior_mean_[kIdentifiedParameters] = {};
  std::vector<double> predicted_;  // (1 + P) x nv
  std::vector<double> start_qpos_, start_qvel_, end_qvel_;
  double start_time_ = 0;
  std::vector<double> commands_;  // ring_ sent commands, then the initial one
  long step_count_ = 0;           // plant steps since construction
  long window_start_ = 0;         // the step the window's start state was measured at
  bool active_[kIdentifiedParameters] = {};
  bool fits_position_ = false;  // the payload's position is estimated: the fit is over all P
  bool planned_mask_[kIdentifiedParameters] = {};
  double lo_[kIdentifiedParameters] = {}, hi_[kIdentifiedParameters] = {};
  double nominal_[kIdentifiedParameters] = {};
  IdentifyEstimate estimate_;
};

}  // namespace wbmppi
