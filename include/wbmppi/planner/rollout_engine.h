#pragma once
/// @file
/// What every sampling planner needs: noisy knot samples, knots -> controls, parallel rollouts,
/// divergence handling and per-sample costs. A planner is an update rule on top of it.

#include <mujoco/mujoco.h>

#include <chrono>
#include <cstdint>
#include <vector>

#include "wbmppi/planner/interpolation.h"
#include "wbmppi/planner/mppi_config.h"
#include "wbmppi/planner/plan.h"
#include "wbmppi/planner/root_paths.h"
#include "wbmppi/planner/thread_pool.h"
#include "wbmppi/task/task.h"

namespace wbmppi {

/// The knot times (relative to a plan's start, [s]) of a sampling config: linear and cubic put K
/// knots evenly over steps 0 .. T-1 (the first at the start, the last at the final step); zero
/// order hold puts knot j at j T dt / K, so each knot holds T/K steps (rounded: every knot at least
/// floor(T/K)); direct has one knot per step.
std::vector<double> KnotTimes(const MppiConfig& config);

/// Expands `planner.sigma` to one noise std per actuator: nu values as given, or a pattern whose
/// length divides nu repeated in actuator order (e.g. one value per joint of a leg, repeated per
/// leg). Throws ConfigError naming the field and the allowed sizes.
std::vector<double> ExpandSigma(const std::vector<double>& sigma, int nu);

/// Owns the planner model (a copy, timestep set to config.dt), one mjData per worker, the spline
/// basis and every per-sample buffer. One iteration of a planner is:
///   Begin(state, nominal plan)   once, on the planning thread: start state, task references
///   Rollouts(nominal knots, i)   sample n = nominal + sigma * NoiseStream(seed, i, n) (n = 0: no
///                                noise), clamped, interpolated, rolled out and scored in parallel
///   read sample_costs / sample_knots / sample_diverged and update the plan.
/// A rollout that diverges (MuJoCo's bad-qacc/qpos/qvel warning counters, or a non-finite state or
/// cost) gets config.divergence_cost and is flagged. Everything is allocated in the constructor;
/// Begin() and Rollouts() are allocation-free and give the same result for any thread count.
class RolloutEngine {
 public:
  /// @param model the planner model (copied). Must have nu > 0 and limited controls.
  /// @param task scores rollouts; must outlive the engine. Throws ConfigError.
  RolloutEngine(const mjModel* model, const MppiConfig& config, Task& task);
  ~RolloutEngine();
  RolloutEngine(const RolloutEngine&) = delete;
  RolloutEngine& operator=(const RolloutEngine&) = delete;

  const mjModel* model() const { return model_; }
  /// The engine's copy, for parameter changes between iterations (Planner::mutable_model).
  mjModel* mutable_model() { return model_; }
  const SplineBasis& basis() const { return basis_; }
  int nu() const { return nu_; }
  int knots() const { return knots_; }
  int samples() const { return config_.samples; }
  int horizon() const { return config_.horizon; }
  double dt() const { return config_.dt; }
  int threads() const { return pool_.size(); }

  /// Noise std per actuator [control units]; live scaling between iterations only.
  const std::vector<double>& sigma() const { return sigma_; }
  void scale_sigma(double factor);

  /// Clamps knot values (K x nu, knot-major) to the actuators' control ranges (with
  /// planner.feedforward, offsets to plus or minus each range's width).
  void ClampKnots(double* knots) const;
  /// A plan that holds controls u from time t [s]: every knot u, or with planner.feedforward
  /// every offset 0 and a one-row feedforward u.
  void ResetKnots(const double* u, double t, Plan* plan) const;
  /// With planner.feedforward, gives `plan` the reference of the last Begin() as its feedforward
  /// (the plan's knots are then offsets from what the rollouts were given); else nothing.
  void AttachReference(Plan* plan) const;
  /// Warm start: knot j of `plan` <- the plan's spline at time + tau_j; anchors it at `time`.
  void ShiftPlan(Plan* plan, double time);
  /// Writes `other` re-sampled at this engine's knot times from other's start time into `plan`
  /// (with planner.feedforward, as offsets: other's own with its feedforward, or other's controls
  /// less plan's feedforward).
  void Resample(const Plan& other, Plan* plan);

  /// Sets the start state (qpos: nq, qvel: nv) at `time` [s] with the plan's controls at that
  /// time, runs mj_forward and lets the task prepare its references for the horizon.
  void Begin(const double* qpos, const double* qvel, double time, const Plan& plan);
  /// Samples around `nominal` (K x nu) with the noise of `iteration`, rolls every sample out from
  /// the start state and scores it. `noise_std` (K x nu, knot-major) gives each knot and actuator
  /// its own noise std; nullptr uses sigma() at every knot.
  void Rollouts(const double* nominal, std::uint64_t iteration, const double* noise_std = nullptr);

  /// A time budget on the wall clock (real time only; lock step never sets one): from now on a
  /// rollout that would end after `deadline` is not started (its predicted length is its worker's
  /// last rollout's). It is excluded, as a diverged one is, with the flag kNotRun and cost
  /// divergence_cost. Sample 0, the nominal, always runs. Clock::time_point::max() (the initial
  /// value): no budget, every sample runs.
  using Clock = std::chrono::steady_clock;
  void set_deadline(Clock::time_point deadline) { deadline_ = deadline; }
  /// Samples (sample x model cells in mode each) not run for the deadline, and all there were,
  /// in the Rollouts() calls since the last Begin().
  int samples_not_run() const { return not_run_; }
  int samples_planned() const { return planned_; }
  /// sample_diverged() flags: 0 ran, 1 diverged, kNotRun not started before the deadline.
  static constexpr char kNotRun = 2;

  /// Domain randomisation (planner.robust): rollouts run in these M models instead of the
  /// planner model (each copied, timestep set to dt, same structure), in config.robust.mode: each
  /// sample in every model with its costs aggregated by config.robust.aggregate (a sample that
  /// diverges in any model is diverged), or sample n in model n mod M. Setup only, not between
  /// iterations of another thread. Throws ConfigError if a model's structure differs.
  void SetRolloutModels(const std::vector<const mjModel*>& models);
  /// M (1 without SetRolloutModels).
  int rollout_models() const { return variants_.empty() ? 1 : static_cast<int>(variants_.size()); }
  /// Rollouts per sample: M in mode each, else 1.
  int rollouts_per_sample() const {
    return config_.robust.mode == RobustMode::kEach ? rollout_models() : 1;
  }
  /// Cost of sample n in model m of the last Rollouts() (mode each with M > 1 only).
  double model_cost(int n, int m) const { return model_costs_[n * rollout_models() + m]; }

  /// Per-sample data of the last Rollouts() (size N): total cost and the exclusion flag (nonzero:
  /// diverged or not run; planners weigh only the samples where it is 0).
  const std::vector<double>& sample_costs() const { return costs_; }
  const std::vector<char>& sample_diverged() const { return diverged_; }
  /// Knots of sample n (K x nu, knot-major) and its clamped controls (T x nu, step-major).
  const double* sample_knots(int n) const;
  const double* sample_controls(int n) const;
  /// The start state of the last Begin() (after mj_forward).
  const mjData* start_state() const { return start_; }

  /// Records every sample's root path in later Rollouts() (the position of the model's first
  /// free joint every `stride` steps; in robust mode each, the first model's rollout). Setup
  /// only; stride >= 1. Throws ConfigError for a model without a free joint. Recording reads
  /// the rollouts' states and changes no result.
  void RecordRootPaths(int stride);
  /// The last Rollouts()' root paths (samples 0 unless recorded); `best` is left -1.
  RootPaths root_paths() const;

 private:
  // Sample n's knots and controls.
  void MakeSample(int n, const double* nominal, std::uint64_t iteration, const double* noise_std);
  // Rolls sample n out in rollout model `model` (-1: the planner model, else variants_[model])
  // from the start state; its cost and divergence flag.
  void Simulate(int worker, int n, int model, double* cost, char* diverged);
  // The first step of a rollout on the worker's primed data of that model (share_first_step):
  // that data after the step, or nullptr when it cannot be used (the caller then steps from
  // scratch).
  const mjData* SharedFirstStep(int worker, int model, const mjModel* m, const double* ctrl);
  void Aggregate();  // model_costs_ -> costs_ (mode each)
  // True if worker's next rollout would end past the deadline (sample n > 0 only); then marks it
  // not run. Else starts timing it (RolloutDone ends that).
  bool SkipForDeadline(int worker, int n, double* cost, char* flag);
  void RolloutDone(int worker);
  void CountNotRun(const std::vector<char>& flags);
  // Root path of sample n: point `index` <- the root position in d's qpos.
  void RecordPoint(int n, int index, const mjData* d);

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
  // share_first_step: per worker and rollout model, a data whose position and velocity stages
  // hold the start state's (mj_step1 once per Begin), and the Begin epoch they were computed in.
  std::vector<mjData*> primed_data_;
  std::vector<std::uint64_t> primed_epoch_;
  std::vector<double> primed_state_;  // per slot: qpos, qvel, act after mj_step1
  std::size_t state_size_ = 0;        // nq + nv + na
  std::uint64_t epoch_ = 1;           // primed_epoch_ 0: never primed
  std::vector<double> shifted_;       // K x nu, warm-start scratch
  std::vector<double> reference_;     // (T + 1) x nu, the task's reference (feedforward only)
  std::vector<double> scratch_;       // 2 x nu
  std::vector<double> sample_knots_;  // N x K x nu
  std::vector<double> sample_ctrl_;   // N x T x nu
  std::vector<double> costs_;
  std::vector<char> diverged_;
  std::vector<mjModel*> variants_;   // M robust rollout models (owned), empty when off
  std::vector<double> model_costs_;  // N x M (mode each)
  std::vector<char> model_diverged_;
  std::vector<double> aggregate_scratch_;  // M
  Clock::time_point deadline_ = Clock::time_point::max();
  std::vector<Clock::time_point> rollout_start_;  // per worker (with a deadline only)
  std::vector<Clock::duration> rollout_length_;   // per worker: its last rollout's
  int not_run_ = 0, planned_ = 0;
  int path_stride_ = 0, path_points_ = 0, root_qpos_ = -1;
  std::vector<double> paths_;  // N x points x 3 (RecordRootPaths)
};

}  // namespace wbmppi
