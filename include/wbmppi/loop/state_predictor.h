#pragma once
/// @file
/// Delay compensation's prediction: the planner model rolled forward from a measured state under
/// the plan being executed, to the time the next plan will act (planner.compensation).

#include <mujoco/mujoco.h>

#include <vector>

#include "wbmppi/planner/plan.h"
#include "wbmppi/plant/mujoco_model.h"

namespace wbmppi {

class StatePredictor {
 public:
  /// @param model the planner model (copied). @param max_step the longest integration step [s]
  /// (the planner's dt).
  StatePredictor(const mjModel* model, double max_step);

  /// Predicts the state `ahead` seconds after `time` from (qpos, qvel), holding plan(t_k) over
  /// each of ceil(ahead / max_step) equal steps. ahead <= 0 copies the state. Allocation-free.
  void Predict(const double* qpos, const double* qvel, double time, const Plan& plan, double ahead);
  const double* qpos() const { return data_->qpos; }
  const double* qvel() const { return data_->qvel; }

 private:
  ModelPtr model_;
  DataPtr data_;
  double max_step_;
};

}  // namespace wbmppi
