#pragma once
/// @file
/// The planner thread every wall-clock loop composes: newest state in, newest plan out, paced.

#include <atomic>
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "wbmppi/eval/run_summary.h"
#include "wbmppi/loop/control_step.h"
#include "wbmppi/loop/epoch_planner.h"
#include "wbmppi/loop/triple_buffer.h"
#include "wbmppi/planner/planner.h"
#include "wbmppi/task/task_program.h"

namespace wbmppi {

/// Owns the thread that runs planner and task program (both owned by the caller, used only by this
/// thread while it runs). Each cycle first runs the between-iterations hook, if one is set (live
/// commands: the only place planner and task change). It then fetches the newest StateSample; in
/// epoch 0 it idles for 1 ms and restarts its pacing, and in a new epoch it restarts the plan from
/// the sample's q_init. It then gives the planner its deadline (planner.time_budget of the period
/// from the iteration's start, or none), plans one step (PlanStep: observe, iterate), publishes the
/// PlanSample and sleeps to the next multiple of 1/rate_hz, or goes on at once after an overrun.
/// States come in through states() (one writer: the plant side), plans go out through plans() (one
/// reader). An exception on the thread stops it; Stop() then rethrows it on the caller's thread.
class PlannerThread {
 public:
  /// @param initial the first state (its shape fixes the buffers'). @param plant_clock if set,
  /// returns the plant's current time [s] and each iteration records its latency (state time ->
  /// plan published, on that clock).
  PlannerThread(Planner& planner, TaskProgram& task, double rate_hz, const StateSample& initial,
                std::function<double()> plant_clock = nullptr);
  ~PlannerThread();  ///< stops the thread (an exception it raised is dropped; call Stop() first)
  PlannerThread(const PlannerThread&) = delete;
  PlannerThread& operator=(const PlannerThread&) = delete;

  /// Runs `hook` on the planner thread before every iteration. Set before Start().
  void set_between_iterations(std::function<void()> hook) { hook_ = std::move(hook); }
  const std::function<void()>& between_iterations() const { return hook_; }
  /// Delay compensation (planner.compensation, when enabled): each iteration plans from the state
  /// predicted ahead over the given latency and actuation delay, plus the running mean of the
  /// measured latency if measure_latency and a plant clock is set. `model` is the planner model
  /// (copied), `dt` the planner's step. Set before Start().
  void set_compensation(const CompensationConfig& c, const mjModel* model, double dt) {
    epochs_.set_compensation(c, model, dt);
  }
  /// The latency the last iteration predicted over [s] (0 without compensation).
  double predicted_ahead_s() const { return ahead_s_.load(std::memory_order_relaxed); }
  /// Replaces the planner (from the hook only: e.g. a rebuilt planner with another horizon).
  void set_planner(Planner& planner) { epochs_.set_planner(planner); }

  void Start();
  /// Stops and joins the thread; rethrows an exception raised on it.
  void Stop();
  /// True once the thread has stopped on an exception (Stop() rethrows it).
  bool failed() const { return failed_.load(std::memory_order_acquire); }

  TripleBuffer<StateSample>& states() { return states_; }
  TripleBuffer<PlanSample>& plans() { return plans_; }

  /// Counters, safe to read while running.
  long iterations() const { return iterations_.load(std::memory_order_relaxed); }
  long overruns() const { return overruns_.load(std::memory_order_relaxed); }
  /// planner.time_budget: iterations that ran fewer samples than they had for the deadline, the
  /// samples not run, and all samples there were.
  long cut_iterations() const { return cut_iterations_.load(std::memory_order_relaxed); }
  long samples_not_run() const { return samples_not_run_.load(std::memory_order_relaxed); }
  long samples_planned() const { return samples_planned_.load(std::memory_order_relaxed); }
  /// Iterations per second of running (not idle) time.
  double rate_hz() const { return rate_hz_.load(std::memory_order_relaxed); }
  /// Per-iteration records; read after Stop() only.
  const std::vector<double>& iteration_ms() const { return iteration_ms_; }
  const std::vector<double>& latency_ms() const { return latency_ms_; }

 private:
  void Loop();

  EpochPlanner epochs_;  // the planner, the task program and the compensation
  double period_s_;
  std::function<double()> plant_clock_;
  std::function<void()> hook_;
  TripleBuffer<StateSample> states_;
  TripleBuffer<PlanSample> plans_;
  std::thread thread_;
  std::atomic<bool> done_{false};
  std::atomic<bool> failed_{false};
  std::exception_ptr error_;
  std::atomic<long> iterations_{0}, overruns_{0};
  std::atomic<long> cut_iterations_{0}, samples_not_run_{0}, samples_planned_{0};
  std::atomic<double> rate_hz_{0};
  std::vector<double> iteration_ms_, latency_ms_;
  double latency_mean_s_ = -1;  // running mean of the measured latency (-1: none yet)
  std::atomic<double> ahead_s_{0};
};

/// A run's real-time statistics from its stopped planner thread: `wall_s` [s] of wall time, in
/// which `covered_s` [s] of plant (or robot) time passed; `control_steps` control ticks after the
/// first, `stale_steps` of them with no new plan since the tick before. The latency is known only
/// where the thread was given a clock.
RealtimeStats RealtimeStatsOf(const PlannerThread& thread, double wall_s, double covered_s,
                              long control_steps, long stale_steps);

}  // namespace wbmppi
