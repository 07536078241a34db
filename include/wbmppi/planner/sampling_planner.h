#pragma once
/// @file
/// What the sampling planners share besides the rollout engine: the plan, its reset, warm start
/// and adoption, noise scaling, and the iteration counter. An algorithm adds only its update rule.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <vector>

#include "wbmppi/planner/mppi_config.h"
#include "wbmppi/planner/plan.h"
#include "wbmppi/planner/planner.h"
#include "wbmppi/planner/rollout_engine.h"
#include "wbmppi/task/task.h"

namespace wbmppi {

/// Base of MppiPlanner, PredictiveSampling, CemPlanner and AnnealedMppi. The plan starts at the
/// model's ctrl midpoint at time 0. Planners without a temperature keep SetTemperature()'s
/// default (false, nothing changes).
class SamplingPlanner : public Planner {
 public:
  /// @param model the planner model; copied (its timestep is set to config.dt). Must have nu > 0
  /// and limited controls. @param task scores rollouts; must outlive the planner. Throws
  /// ConfigError if config and model disagree (e.g. sigma size).
  SamplingPlanner(const mjModel* model, const MppiConfig& config, Task& task);

  void ResetPlan(const double* u, double t) override;
  void AdoptPlan(const Plan& other) override;
  const Plan& plan() const override { return plan_; }
  double nominal_cost() const override { return engine_.sample_costs()[0]; }
  double best_cost() const override;
  int rollouts_per_iteration() const override {
    return engine_.samples() * engine_.rollouts_per_sample();
  }
  int threads() const override { return engine_.threads(); }
  mjModel* mutable_model() override {
    return engine_.rollout_models() > 1 ? nullptr : engine_.mutable_model();
  }
  std::uint64_t iteration() const override { return iteration_; }
  void RecordRootPaths(int stride) override { engine_.RecordRootPaths(stride); }
  RootPaths root_paths() const override;
  bool SetTemperature(double) override { return false; }
  bool ScaleNoise(double factor) override;
  double temperature() const override { return 0; }
  const std::vector<double>& noise_scale() const override { return engine_.sigma(); }
  double time_budget() const override { return config_.time_budget; }
  void set_deadline(std::chrono::steady_clock::time_point deadline) override {
    engine_.set_deadline(deadline);
  }
  int samples_not_run() const override { return engine_.samples_not_run(); }
  int samples_planned() const override { return engine_.samples_planned(); }

  /// Domain-randomised rollouts in these models (RolloutEngine::SetRolloutModels). Setup only.
  void SetRolloutModels(const std::vector<const mjModel*>& models) {
    engine_.SetRolloutModels(models);
  }

  const MppiConfig& config() const { return config_; }
  const mjModel* model() const { return engine_.model(); }
  const RolloutEngine& engine() const { return engine_; }
  const std::vector<double>& sigma() const { return engine_.sigma(); }
  /// Per-sample data of the last Rollouts() (size N): total cost and whether it diverged.
  const std::vector<double>& sample_costs() const { return engine_.sample_costs(); }
  const std::vector<char>& sample_diverged() const { return engine_.sample_diverged(); }
  /// Knots of sample n of the last Rollouts(), knot-major (K x nu).
  const double* sample_knots(int n) const { return engine_.sample_knots(n); }
  /// Interpolated, clamped controls of sample n of the last Rollouts(), step-major (T x nu).
  const double* sample_controls(int n) const { return engine_.sample_controls(n); }
  /// The start state of the last iteration (after mj_forward).
  const mjData* start_state() const { return engine_.start_state(); }

 protected:
  /// Index of the lowest-cost sample that did not diverge, -1 if every one diverged (ties: the
  /// lowest index, so the nominal wins a tie).
  int BestSample() const;

  MppiConfig config_;
  RolloutEngine engine_;
  Plan plan_;
  std::uint64_t iteration_ = 0;
};

}  // namespace wbmppi
