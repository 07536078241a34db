#pragma once
/// @file
/// Whole-body MPPI over spline knots of joint targets (the paper's Algorithm 1, SPEC S4).

#include <mujoco/mujoco.h>

#include <cstdint>
#include <vector>

#include "wbmppi/planner/mppi_config.h"
#include "wbmppi/planner/plan.h"
#include "wbmppi/planner/planner.h"
#include "wbmppi/planner/rollout_engine.h"
#include "wbmppi/task/task.h"

namespace wbmppi {

/// MPPI as an update rule on the RolloutEngine. One iteration: warm start (the previous plan
/// evaluated at its new knot times: a shift in time; past the horizon the last value is held),
/// N rollouts around the nominal (sample 0 = nominal, no noise), weights from the costs (eq. 1 or
/// its min-max normalised form), the weighted average of the sample knots (eq. 2), clamped. If
/// every sample diverged the plan is kept.
///
/// Everything is allocated in the constructor; Iterate() does not touch the heap, take locks other
/// than the pool's, throw or do I/O. Sample n of iteration i draws its noise from NoiseStream(seed,
/// i, n), so the result does not depend on the thread count.
class MppiPlanner : public Planner {
 public:
  /// @param model the planner model; copied (its timestep is set to config.dt). Must have nu > 0
  /// and limited controls. @param task scores rollouts; must outlive the planner. Throws
  /// ConfigError if config and model disagree (e.g. sigma size). The plan starts at the model's
  /// ctrl midpoint at time 0.
  MppiPlanner(const mjModel* model, const MppiConfig& config, Task& task);

  void ResetPlan(const double* u, double t) override;
  const Plan& Iterate(const double* qpos, const double* qvel, double time) override;
  void AdoptPlan(const Plan& other) override;
  const Plan& plan() const override { return plan_; }
  double nominal_cost() const override { return engine_.sample_costs()[0]; }
  double best_cost() const override;
  int rollouts_per_iteration() const override { return engine_.samples(); }
  int threads() const override { return engine_.threads(); }
  std::uint64_t iteration() const override { return iteration_; }

  bool SetTemperature(double lambda) override;
  bool ScaleNoise(double factor) override;
  double temperature() const override { return config_.lambda; }
  const std::vector<double>& noise_scale() const override { return engine_.sigma(); }
  const std::vector<double>& sigma() const { return engine_.sigma(); }

  const MppiConfig& config() const { return config_; }
  const mjModel* model() const { return engine_.model(); }
  const RolloutEngine& engine() const { return engine_; }

  /// Per-sample data of the last iteration (size N): total cost, weight, and whether it diverged.
  const std::vector<double>& sample_costs() const { return engine_.sample_costs(); }
  const std::vector<double>& sample_weights() const { return weights_; }
  const std::vector<char>& sample_diverged() const { return engine_.sample_diverged(); }
  /// Knots of sample n of the last iteration, knot-major (K x nu).
  const double* sample_knots(int n) const { return engine_.sample_knots(n); }
  /// Interpolated, clamped controls of sample n of the last iteration, step-major (T x nu).
  const double* sample_controls(int n) const { return engine_.sample_controls(n); }
  /// The start state of the last iteration (after mj_forward).
  const mjData* start_state() const { return engine_.start_state(); }

  /// Computes normalised weights from costs (size n) into weights (size n); samples flagged in
  /// `excluded` get weight 0. Returns false (and all-zero weights) if every sample is excluded.
  /// Exposed for tests; allocation-free.
  static bool ComputeWeights(const double* costs, const char* excluded, int n, double lambda,
                             Weighting weighting, double* weights);

 private:
  MppiConfig config_;
  RolloutEngine engine_;
  Plan plan_;
  std::vector<double> weights_;
  std::uint64_t iteration_ = 0;
};

}  // namespace wbmppi
