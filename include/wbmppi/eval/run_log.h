#pragma once
/// @file
/// The per-control-step CSV log of a run, written and flushed row by row.

#include <mujoco/mujoco.h>

#include <cstdio>
#include <functional>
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
  const double* estimate =
      nullptr;  ///< est. root x y z qw qx qy qz vx vy vz (logs with an estimator)
  /// nu, the ctrl the actuators apply from `time` on (logs with an actuation delay: the command
  /// given the delay earlier).
  const double* applied = nullptr;
  /// The extra columns' values (logs with extra columns), in their order.
  const double* extra = nullptr;
};

/// The names of the state columns of a log of this model, in order: qpos by joint, qvel by joint,
/// ctrl by actuator (they follow time, phase, goal_x, goal_y, goal_z).
std::vector<std::string> LogStateColumns(const mjModel* model);

/// CSV with a header naming every column (time, phase, goal, qpos by joint, qvel by joint, ctrl by
/// actuator, costs, planning time). Each row is flushed, so a crash or Ctrl-C loses nothing
/// written.
class RunLog {
 public:
  /// Opens `path` for writing; throws ConfigError if it cannot.
  /// @param estimate add the estimator's root pose and velocity columns (est_*) beside the truth.
  /// @param applied add the applied ctrl columns (applied_<actuator>) after those.
  /// @param extra the names of further columns after all others (the identifier's estimates).
  RunLog(const std::string& path, const mjModel* model, bool estimate = false, bool applied = false,
         std::vector<std::string> extra = {});
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;

  void Write(const LogRow& row);

  /// Called with each row's text (no newline) after it is written: e.g. a video recorder, which
  /// then sees exactly what a later `wbmppi render` reads back from the file.
  void set_observer(std::function<void(const std::string& line)> observer) {
    observer_ = std::move(observer);
  }
  /// The header line (column names, no newline).
  const std::string& header() const { return header_; }

 private:
  void Append(const char* fmt, double value);
  std::FILE* file_ = nullptr;
  std::string header_, line_;
  std::function<void(const std::string&)> observer_;
  int nq_ = 0, nv_ = 0, nu_ = 0;
  bool estimate_ = false, applied_ = false;
  int extra_ = 0;
};

}  // namespace wbmppi
