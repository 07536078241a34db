#pragma once
/// @file
/// Whole-body MPPI over spline knots of joint targets (the paper's Algorithm 1; docs/PLANNERS.md).

#include <mujoco/mujoco.h>

#include <cstdint>
#include <vector>

#include "wbmppi/planner/mppi_config.h"
#include "wbmppi/planner/plan.h"
#include "wbmppi/planner/planner.h"
#include "wbmppi/planner/rollout_engine.h"
#include "wbmppi/planner/sampling_planner.h"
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
class MppiPlanner : public SamplingPlanner {
 public:
  /// See SamplingPlanner. Throws ConfigError if config and model disagree (e.g. sigma size).
  MppiPlanner(const mjModel* model, const MppiConfig& config, Task& task);

  const Plan& Iterate(const double* qpos, const double* qvel, double time) override;

  bool SetTemperature(double lambda) override;
  double temperature() const override { return config_.lambda; }

  /// Weights of the samples of the last iteration (size N).
  const std::vector<double>& sample_weights() const { return weights_; }

  /// Computes normalised weights from costs (size n) into weights (size n); samples flagged in
  /// `excluded` get weight 0. Returns false (and all-zero weights) if every sample is excluded.
  /// Exposed for tests; allocation-free.
  static bool ComputeWeights(const double* costs, const char* excluded, int n, double lambda,
                             Weighting weighting, double* weights);
  /// knots (K x nu) <- sum_n weights[n] * engine.sample_knots(n), clamped (eq. 2). Allocation-free.
  static void WeightedAverage(const RolloutEngine& engine, const double* weights, double* knots);

 private:
  std::vector<double> weights_;
};

}  // namespace wbmppi
