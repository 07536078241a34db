#include "wbmppi/loop/identified_planner_model.h"

#include "wbmppi/config/config_error.h"

namespace wbmppi {

void RequireIdentifiableEstimate(bool same_layout) {
  if (!same_layout)
    throw ConfigError(
        "section 'identify': the identifier reads the estimate, which needs the planner model's "
        "state layout to be the robot model's (this planner model is reduced)");
}

IdentifiedPlannerModel::IdentifiedPlannerModel(Planner& planner, const RobotConfig& robot,
                                               const IdentifyConfig& config)
    : planner_(planner) {
  mjModel* m = planner.mutable_model();
  if (!m)
    throw ConfigError(
        "field 'identify.plan_on_estimate': the planner rolls out planner.robust's models; plan "
        "on the estimate with planner.robust.models 1");
  const int root = RobotDescription::FromModel(m, robot, "planner").root_body;
  writer_ = std::make_unique<ParameterWriter>(m, root, config);
  scratch_ = DataPtr(mj_makeData(m));
}

void IdentifiedPlannerModel::Apply(const PlannedParameters& planned) {
  writer_->Write(planner_.mutable_model(), scratch_.get(), planned.value.data(),
                 planned.apply.data());
}

}  // namespace wbmppi
