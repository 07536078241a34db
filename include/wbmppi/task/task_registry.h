#pragma once
/// @file
/// Task kinds by name (`task.kind`): each task program registers a factory once, in its own source
/// file (RegisterTaskKind from a namespace-scope initialiser; docs/TASKS.md has the example), and
/// the loop builds the kind a config names.

#include <mujoco/mujoco.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "wbmppi/robot/robot_description.h"
#include "wbmppi/task/task_program.h"

namespace wbmppi {

struct WalkTaskConfig;

/// What a task factory is given: the planner model and the config's task and robot sections.
struct TaskSetup {
  const mjModel* model = nullptr;          ///< the planner model
  const WalkTaskConfig* config = nullptr;  ///< the `task` section
  int max_horizon = 0;  ///< the longest horizon an iteration will ask for [steps]
  const RobotConfig* robot = nullptr;
  std::string keyframe;  ///< model.keyframe
};

using TaskFactory = std::function<std::unique_ptr<TaskProgram>(const TaskSetup&)>;

/// Registers `kind` (call from a namespace-scope initialiser). Returns true; a kind registered
/// twice keeps its first factory and returns false.
bool RegisterTaskKind(const std::string& kind, TaskFactory factory);

/// True if `kind` is registered.
bool IsTaskKind(const std::string& kind);

/// The registered kinds, sorted, comma separated (for error messages).
std::string TaskKindNames();

/// Builds a task of `kind`; throws ConfigError "field 'task.kind': ..." for an unregistered one.
std::unique_ptr<TaskProgram> MakeTask(const std::string& kind, const TaskSetup& setup);

}  // namespace wbmppi
