#pragma once
/// @file
/// The real-time loop behind `wbmppi view`, with live commands: goal moves, phase jumps, pause and
/// step, cost weights, lambda, sigma, samples and horizon. A front end of the loop core
/// (closed_loop.h) on the wall clock, unbounded, so it has what every loop has (delay
/// compensation, the estimator, observation delay, pushes). Knows no GUI: a viewer (or a test)
/// calls the commands and reads snapshots; the planner knows nothing of either.

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "wbmppi/config/run_config.h"
#include "wbmppi/loop/closed_loop.h"

namespace wbmppi {

/// What the viewer draws and prints, copied under a mutex (never by the planner's hot path).
struct LiveSnapshot {
  double time = 0;                 ///< plant time [s]
  std::vector<double> qpos, qvel;  ///< plant state
  std::array<double, 3> goal{};
  int phase = 0, phases = 0;
  bool paused = false;
  double lambda = 0, sigma0 = 0;  ///< current temperature and first actuator's sigma
  int samples = 0, horizon = 0;
  std::string algorithm;           ///< planner.algorithm of the running planner
  int rollouts = 0;                ///< its rollouts per control step (samples x refinements)
  std::vector<double> weights;     ///< cost term weights
  std::vector<std::string> terms;  ///< cost term residual names
  double planning_hz = 0;          ///< iterations per second over the last second
  /// Control steps so far that ran on a stale plan (ClosedLoop::stale_steps), as a fraction.
  double stale_plan_fraction = 0;
  /// Samples not run for planner.time_budget so far, as a fraction of all (0 without a budget).
  double samples_not_run_fraction = 0;
  /// The online identifier's estimate (identify.enabled), per parameter in IdentifiedParameter
  /// order: estimated, identified, value and std.
  bool identifying = false;
  std::array<bool, kIdentifiedParameters> id_estimated{}, id_identified{};
  std::array<double, kIdentifiedParameters> id_mean{}, id_std{};
  long iterations = 0;  ///< planner iterations since Start()
  double cost_nominal = 0;
  long commands_applied = 0;
  int plan_knots = 0;      ///< knots of the plan the plant runs
  double plan_span_s = 0;  ///< its last knot's time after its start [s]
  std::string message;     ///< why the last rejected live change was rejected ("" if none)
  long rejected = 0;       ///< live changes rejected so far
};

class LiveSession {
 public:
  static constexpr int kMaxHorizon = 200;  ///< horizon limit for live changes [steps]

  /// Builds plant, task and planner (and the estimator with estimator.enabled). Throws
  /// ConfigError. Every live
  /// change is validated before it is applied: an invalid one (a horizon or sample count out of
  /// range, knots the interpolation cannot use, a non-positive factor) changes nothing and sets
  /// LiveSnapshot::message.
  explicit LiveSession(const RunConfig& config);
  ~LiveSession();  ///< stops both threads first

  /// Starts the plant thread (wall clock) and the planner thread.
  void Start();
  /// Stops both threads; rethrows an error raised on either (once).
  void Stop();

  // Commands: thread-safe, queued, applied by the planner thread before its next iteration.
  void MoveGoal(double dx, double dy);  ///< the current phase's goal, by dx, dy [m]
  void SetGoal(double x, double y);     ///< the current phase's goal at x, y [m]
  void JumpPhase(int delta);            ///< to phase index + delta (clamped)
  void ScaleWeight(int term, double factor);
  void ScaleLambda(double factor);
  void ScaleSigma(double factor);
  void SetSamples(int samples);  ///< rebuilds the planner (plan carried over), 1 .. 100000
  void SetHorizon(int steps);    ///< rebuilds the planner, 2 .. kMaxHorizon
  /// Rebuilds the planner with another planner.algorithm (mppi, predictive_sampling, cem,
  /// annealed_mppi), keeping samples, horizon, lambda, sigma and the plan; each algorithm's own
  /// fields (planner.cem.*, planner.annealed.*) come from the config. An unknown name is rejected.
  void SetAlgorithm(const std::string& name);
  /// The next (delta 1) or previous (-1) algorithm in PlannerAlgorithmNames() order, wrapping.
  void CycleAlgorithm(int delta);
  void TogglePause();  ///< the plant stops (the planner keeps planning)
  void StepOnce();     ///< while paused: advance one planner period

  LiveSnapshot Snapshot() const;
  /// Blocks until every command queued before the call has been applied (for tests and scripts).
  void WaitApplied();
  /// If either thread stopped on an error: stops the session and rethrows it. Else nothing.
  void Check();

 private:
  void Queue(std::function<void()> command);
  bool RunStep();                                        // plant thread: false while paused
  void AfterStep(const mjData* d, const PlanSample& p);  // plant thread: the snapshot
  void Rebuild(MppiConfig config);
  void BetweenIterations();
  void Reject(const std::string& why);

  RunConfig config_;
  MppiConfig planner_config_;  // the live planner's settings (sigma per actuator)
  ClosedLoop loop_;
  PlanningStack& stack_;           // loop_'s
  PlannerThread& planner_thread_;  // loop_'s
  int snapshot_every_ = 1;         // plant steps between snapshots (100 Hz)
  long steps_ = 0;                 // plant thread only

  mutable std::mutex mutex_;  // commands, snapshot, pause
  std::condition_variable applied_cv_;
  std::vector<std::function<void()>> commands_;
  long queued_ = 0, applied_ = 0;
  LiveSnapshot snapshot_;
  bool paused_ = false;
  int steps_to_run_ = 0;  // while paused
  std::atomic<bool> done_{false};
  std::atomic<bool> failed_{false};  // the plant thread stopped on an error
  std::exception_ptr error_;         // its error, read after joining it
  std::thread plant_thread_;
  std::vector<std::function<void()>> batch_;                  // planner thread only
  std::deque<std::chrono::steady_clock::time_point> recent_;  // planner thread only
};

}  // namespace wbmppi
