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

std::map<std::string, TaskSectionType>& Sections() {
  static std::map<std::string, TaskSectionType> sections;
  return sections;
}

}  // namespace

bool RegisterTaskKind(const std::string& kind, TaskFactory factory) {
  return Registry().emplace(kind, std::move(factory)).second;
}

namespace internal {
bool RegisterTaskSection(const std::string& kind, TaskSectionType type) {
  if (Registry().count(kind)) return false;
  return Sections().emplace(kind, std::move(type)).second;
}
}  // namespace internal

TaskSection& TaskSection::operator=(const TaskSection& o) {
  if (this == &o) return *this;
  kind_ = o.kind_;
  type_ = o.type_;
  value_ = o.value_ ? type_.copy(o.value_.get()) : nullptr;
  return *this;
}

void TaskSection::Bind(const std::string& kind) {
  if (kind == kind_ && (value_ || !Sections().count(kind))) return;
  kind_ = kind;
  const auto it = Sections().find(kind);
  if (it == Sections().end()) {
    type_ = TaskSectionType{};
    value_ = nullptr;
  } else {
    type_ = it->second;
    value_ = type_.copy(nullptr);
  }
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
