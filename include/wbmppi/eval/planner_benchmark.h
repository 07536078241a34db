#pragma once
/// @file
/// Planner throughput against raw MuJoCo throughput, measured in one process (issue: wbmppi bench).

#include <mujoco/mujoco.h>

#include <string>

#include "wbmppi/planner/mppi_config.h"
#include "wbmppi/task/task.h"

namespace wbmppi {

struct BenchmarkResult {
  int samples = 0, horizon = 0, knots = 0, threads = 0;
  std::string interpolation;
  double rate_hz = 0;              ///< 1 / median planning iteration time
  double iteration_ms_p50 = 0;     ///< planning iteration, median [ms]
  double iteration_ms_p99 = 0;     ///< planning iteration, 99th percentile [ms]
  double raw_steps_per_s = 0;      ///< mj_step calls per second: N x T steps, same pool, no planner
  double planner_steps_per_s = 0;  ///< N x T / median iteration time
  double efficiency = 0;           ///< planner_steps_per_s / raw_steps_per_s
};

/// Runs `iterations` planning iterations from the model's keyframe 0 (after `warmup` unmeasured
/// ones). After each one it replays the same N x T steps raw: every sample's controls from the same
/// start state, on a pool of the same size, with no planner around them (no sampling,
/// interpolation, cost or update). Medians of both give the efficiency; interleaving exposes both
/// to the same machine load.
BenchmarkResult MeasurePlanner(const mjModel* model, Task& task, const MppiConfig& config,
                               int iterations, int warmup = 5);

/// One JSON object (a single line) with every field of the result.
std::string ToJson(const BenchmarkResult& result);

}  // namespace wbmppi
