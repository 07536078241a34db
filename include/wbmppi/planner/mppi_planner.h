#pragma once
/// @file
/// Whole-body MPPI over spline knots of joint targets (the paper's Algorithm 1, SPEC S4).

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "wbmppi/planner/mppi_config.h"
#include "wbmppi/planner/plan.h"
#include "wbmppi/planner/thread_pool.h"
#include "wbmppi/task/task.h"

namespace wbmppi {

/// One planning iteration: reset every rollout to the given state, sample N knot sets around the
/// nominal (sample 0 = nominal, no noise), clamp them to the actuator control ranges, interpolate
/// to T steps, roll out in parallel (one mjData per worker), score with the Task, weight (eq. 1 or
/// its min-max normalised form), average (eq. 2), clamp, and publish a time-indexed Plan. The next
/// iteration warm-starts by evaluating the previous plan at its new knot times (a shift in time;
/// past the horizon the last value is held).
///
/// Everything is allocated in the constructor; Iterate() does not touch the heap, take locks other
/// than the pool's, throw or do I/O. Sample n of iteration i draws its noise from NoiseStream(seed,
/// i, n), so the result does not depend on the thread count.
class MppiPlanner {
 public:
  /// @param model the planner model; copied (its timestep is set to config.dt). Must have nu > 0
  /// and limited controls. @param task scores rollouts; must outlive the planner. Throws
  /// ConfigError if config and model disagree (e.g. sigma size).
  MppiPlanner(const mjModel* model, const MppiConfig& config, Task& task);
  ~MppiPlanner();
  MppiPlanner(const MppiPlanner&) = delete;
  MppiPlanner& operator=(const MppiPlanner&) = delete;

  /// Sets every knot of the nominal plan to u (nu values) and anchors it at time t [s].
  void ResetPlan(const double* u, double t);

  /// Runs one iteration from the state (qpos: nq, qvel: nv) at time t [s]; returns the new plan.
  /// The first call warm-starts from ResetPlan (or from the model's ctrl midpoint if never reset).
  const Plan& Iterate(const double* qpos, const double* qvel, double time);

  /// Live tuning, between iterations only (the caller's planning thread; never during Iterate):
  /// temperature lambda (> 0) and the noise scale of every actuator (sigma_i *= factor > 0).
  /// Allocation-free. Samples, horizon and interpolation need a new planner (see AdoptPlan).
  void set_lambda(double lambda);
  void scale_sigma(double factor);
  const std::vector<double>& sigma() const { return sigma_; }
  /// Takes over another plan, re-sampled at this planner's knot times from its start time (e.g.
  /// after rebuilding the planner with another N or T): no jump in the commanded controls.
  void AdoptPlan(const Plan& other);

  const Plan& plan() const { return plan_; }
  const MppiConfig& config() const { return config_; }
  const mjModel* model() const { return model_; }
  int threads() const { return pool_.size(); }
  std::uint64_t iteration() const { return iteration_; }

  /// Per-sample data of the last iteration (size N): total cost, weight, and whether it diverged.
  const std::vector<double>& sample_costs() const { return costs_; }
  const std::vector<double>& sample_weights() const { return weights_; }
  const std::vector<char>& sample_diverged() const { return diverged_; }
  /// Knots of sample n of the last iteration, knot-major (K x nu).
  const double* sample_knots(int n) const;
  /// Interpolated, clamped controls of sample n of the last iteration, step-major (T x nu).
  const double* sample_controls(int n) const;
  /// The start state of the last iteration (after mj_forward).
  const mjData* start_state() const { return start_; }
  /// Cost of sample 0 (the nominal before the update) and of the best sample in the last iteration.
  double nominal_cost() const { return costs_[0]; }
  double best_cost() const;

  /// Computes normalised weights from costs (size n) into weights (size n); samples flagged in
  /// `excluded` get weight 0. Returns false (and all-zero weights) if every sample is excluded.
  /// Exposed for tests; allocation-free.
  static bool ComputeWeights(const double* costs, const char* excluded, int n, double lambda,
                             Weighting weighting, double* weights);

 private:
  void WarmStart(double time);
  void RolloutSample(int worker, int n);
  void ClampKnots(double* knots) const;

  MppiConfig config_;
  Task& task_;
  mjModel* model_ = nullptr;
  int nu_ = 0;
  int knots_ = 0;
  SplineBasis basis_;
  std::vector<double> step_weights_;  // T x K interpolation matrix for rollout steps
  std::vector<double> sigma_;         // nu
  ThreadPool pool_;
  mjData* start_ = nullptr;
  std::vector<mjData*> worker_data_;
  Plan plan_;
  std::vector<double> shifted_;       // K x nu, warm-start scratch
  std::vector<double> sample_knots_;  // N x K x nu
  std::vector<double> sample_ctrl_;   // N x T x nu
  std::vector<double> costs_;
  std::vector<double> weights_;
  std::vector<char> diverged_;
  std::uint64_t iteration_ = 0;
};

}  // namespace wbmppi
