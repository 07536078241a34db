#include "wbmppi/task/task_registry.h"

#include <map>

#include "wbmppi/config/config_error.h"

namespace wbmppi {
namespace {

// Function-local, so registration from other files' static initialisers finds it built.
std::map<std::string, TaskFactory>& Registry() {
  static std::map<std::string, TaskFactory> registry;
  return registry;
}

}  // namespace

bool RegisterTaskKind(const std::string& kind, TaskFactory factory) {
  return Registry().emplace(kind, std::move(factory)).second;
}

bool IsTaskKind(const std::string& kind) { return Registry().count(kind) > 0; }

std::string TaskKindNames() {
  std::string out;
  for (const auto& [kind, factory] : Registry()) out += (out.empty() ? "" : ", ") + kind;
  return out;
}

std::unique_ptr<TaskProgram> MakeTask(const std::string& kind, const TaskSetup& setup) {
  const auto it = Registry().find(kind);
  if (it == Registry().end())
    throw ConfigError("field 'task.kind': '" + kind + "' is not a registered task kind; " +
                      "registered: " + TaskKindNames());
  return it->second(setup);
}

}  // namespace wbmppi
