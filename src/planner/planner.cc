#include "wbmppi/planner/planner.h"

#include "wbmppi/planner/annealed_mppi.h"
#include "wbmppi/planner/cem_planner.h"
#include "wbmppi/planner/mppi_planner.h"
#include "wbmppi/planner/predictive_sampling.h"

namespace wbmppi {

namespace {

std::unique_ptr<SamplingPlanner> Make(const mjModel* model, const MppiConfig& config, Task& task) {
  switch (config.algorithm) {
    case PlannerAlgorithm::kPredictiveSampling:
      return std::make_unique<PredictiveSampling>(model, config, task);
    case PlannerAlgorithm::kCem:
      return std::make_unique<CemPlanner>(model, config, task);
    case PlannerAlgorithm::kAnnealedMppi:
      return std::make_unique<AnnealedMppi>(model, config, task);
    case PlannerAlgorithm::kMppi:
      break;
  }
  return std::make_unique<MppiPlanner>(model, config, task);
}

}  // namespace

std::unique_ptr<Planner> MakePlanner(const mjModel* model, const MppiConfig& config, Task& task,
                                     const std::vector<const mjModel*>& rollout_models) {
  std::unique_ptr<SamplingPlanner> p = Make(model, config, task);
  if (!rollout_models.empty()) p->SetRolloutModels(rollout_models);
  return p;
}

}  // namespace wbmppi
