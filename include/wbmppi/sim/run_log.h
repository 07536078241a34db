#pragma once
/// @file
/// The per-control-step CSV log of a run, written and flushed row by row.

#include <mujoco/mujoco.h>

#include <cstdio>
#include <string>
#include <vector>

namespace wbmppi {

/// One control step as logged.
struct LogRow {
  double time = 0;               ///< plant time at the start of the step [s]
  int phase = 0;                 ///< goal phase index
  const double* goal = nullptr;  ///< 3
  const double* qpos = nullptr;  ///< plant nq
  const double* qvel = nullptr;  ///< plant nv
  const double* ctrl = nullptr;  ///< nu, the plan at `time`
  double cost_nominal = 0;
  double cost_best = 0;
  double planning_ms = 0;
};

/// CSV with a header naming every column (time, phase, goal, qpos by joint, qvel by joint, ctrl by
/// actuator, costs, planning time). Each row is flushed, so a crash or Ctrl-C loses nothing
/// written.
class RunLog {
 public:
  /// Opens `path` for writing; throws ConfigError if it cannot.
  RunLog(const std::string& path, const mjModel* model);
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;

  void Write(const LogRow& row);

 private:
  std::FILE* file_ = nullptr;
  int nq_ = 0, nv_ = 0, nu_ = 0;
};

}  // namespace wbmppi
