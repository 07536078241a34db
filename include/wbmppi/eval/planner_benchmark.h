#pragma once
/// @file
/// Planner throughput against raw MuJoCo throughput, measured in one process (issue: wbmppi bench).

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "wbmppi/planner/mppi_config.h"
#include "wbmppi/task/task.h"
#include "wbmppi/task/task_program.h"

namespace wbmppi {

struct BenchmarkResult {
  std::string algorithm;  ///< planner.algorithm
  int samples = 0, horizon = 0, knots = 0, threads = 0;
  int rollouts = 0;    ///< rollouts per planning iteration (samples x refinements)
  int iterations = 0;  ///< measured planning iterations
  std::string interpolation;
  double rate_hz = 0;              ///< 1 / median planning iteration time
  double iteration_ms_p50 = 0;     ///< planning iteration, median [ms]
  double iteration_ms_p99 = 0;     ///< planning iteration, 99th percentile [ms]
  double raw_steps_per_s = 0;      ///< mj_step calls per second: N x T steps, same pool, no planner
  double planner_steps_per_s = 0;  ///< N x T / median iteration time
  double efficiency = 0;           ///< planner_steps_per_s / raw_steps_per_s
};

/// Runs `iterations` planning iterations of the config's planner (planner.algorithm) from the
/// model's keyframe 0 (after `warmup` unmeasured ones). After each one it replays as many steps
/// raw (rollouts x T): the last round's sample controls from the same start state, once per round,
/// on a pool of the same size, with no planner around them (no sampling, interpolation, cost or
/// update). Medians of both give the efficiency; interleaving exposes both to the same machine
/// load. `rollout_models`: planner.robust's randomised models (MakePlanner), empty for none.
BenchmarkResult MeasurePlanner(const mjModel* model, Task& task, const MppiConfig& config,
                               int iterations, int warmup = 5,
                               const std::vector<const mjModel*>& rollout_models = {});

/// A planning start in the planner model's layout.
struct PlanningStart {
  double time = 0;           ///< [s]
  std::vector<double> qpos;  ///< planner nq
  std::vector<double> qvel;  ///< planner nv
};

/// As MeasurePlanner, but from the states of a run (e.g. its log, `wbmppi bench --states`):
/// iteration i lets the task program observe starts[i] (its goal phases advance as in the run)
/// and plans from it, each start once, in order, none unmeasured. The plan starts from `ctrl0`
/// (nu) at the first start's time. Throws IoError for no starts (an empty log) and ConfigError for
/// a start whose size is not the model's.
BenchmarkResult MeasurePlannerOnStates(const mjModel* model, TaskProgram& task,
                                       const MppiConfig& config,
                                       const std::vector<PlanningStart>& starts,
                                       const double* ctrl0,
                                       const std::vector<const mjModel*>& rollout_models = {});

/// One JSON object (a single line) with every field of the result.
std::string ToJson(const BenchmarkResult& result);

}  // namespace wbmppi
