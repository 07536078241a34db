#pragma once
/// @file
/// The planner's own model following the online identifier (identify.plan_on_estimate): checked
/// at setup, written between iterations on the thread that plans. Shared by the loop core and the
/// bridge's controller.

#include <memory>

#include "wbmppi/identify/model_identifier.h"
#include "wbmppi/identify/parameter_writer.h"
#include "wbmppi/planner/planner.h"
#include "wbmppi/robot/robot_description.h"

namespace wbmppi {

/// Throws ConfigError unless the identifier, reading the estimate (in the planner model's
/// layout), can be given states in the layout of its model: `same_layout` says whether the
/// planner model's state layout is the identification model's (a reduced planner model is not).
void RequireIdentifiableEstimate(bool same_layout);

class IdentifiedPlannerModel {
 public:
  /// Throws ConfigError naming identify.plan_on_estimate when the planner rolls out other models
  /// (planner.robust), or the model cannot take an estimated parameter.
  IdentifiedPlannerModel(Planner& planner, const RobotConfig& robot, const IdentifyConfig& config);
  /// Writes the planned values into the planner's model: between its iterations, on the thread
  /// that runs them. Allocation-free.
  void Apply(const PlannedParameters& planned);

 private:
  Planner& planner_;
  std::unique_ptr<ParameterWriter> writer_;
  DataPtr scratch_;
};

}  // namespace wbmppi
