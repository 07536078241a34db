#pragma once
/// @file
/// Reading back the rows of a run's log.csv (RunLog): the states a run went through.

#include <mujoco/mujoco.h>

#include <array>
#include <string>
#include <vector>

namespace wbmppi {

/// One logged control step: time, goal phase and goal, and the plant's state and the plan's
/// controls at that time.
struct LoggedState {
  double time = 0;  ///< [s]
  int phase = 0;
  std::array<double, 3> goal{};  ///< [m]
  std::vector<double> qpos;      ///< plant nq
  std::vector<double> qvel;      ///< plant nv (empty when the parser reads qpos only)
  std::vector<double> ctrl;      ///< nu (empty when the parser reads qpos only)
};

/// Reads log.csv rows by the column layout RunLog writes for a model: time, phase, goal_x/y/z,
/// then qpos, qvel and ctrl (LogStateColumns).
class LogParser {
 public:
  /// @param model the plant model the log was written for; @param full read qvel and ctrl too
  /// (a video needs qpos only). Throws ConfigError if the header does not start with time,
  /// phase and goal, or if a column it reads is not the model's (a log of another model).
  LogParser(const std::string& header, const mjModel* model, bool full = false);
  /// False for a malformed line.
  bool Parse(const std::string& line, LoggedState* out) const;

 private:
  int nq_, nv_ = 0, nu_ = 0;
};

/// Every row of the log at `path` (qpos, qvel and ctrl of `model`), in order. Throws IoError if the
/// file cannot be read, ConfigError naming the file (and line) for a header or row that is not a
/// log of this model.
std::vector<LoggedState> ReadLog(const std::string& path, const mjModel* model);

}  // namespace wbmppi
