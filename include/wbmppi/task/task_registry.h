#pragma once
/// @file
/// Task kinds by name (`task.kind`): each task program registers a factory once, in its own source
/// file (RegisterTaskKind from a namespace-scope initialiser; docs/TASKS.md has the example), and
/// the loop builds the kind a config names. A kind may bring its own config section,
/// `task.<kind>`: a plain struct with a `Visit` list, registered with it (TaskSection).

#include <mujoco/mujoco.h>

#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <typeindex>
#include <vector>

#include "wbmppi/config/fields.h"
#include "wbmppi/robot/robot_description.h"
#include "wbmppi/task/task_program.h"

namespace wbmppi {

struct WalkTaskConfig;

/// How a kind's own config struct is made, copied, read and written (TaskSection's type).
struct TaskSectionType {
  std::type_index type = typeid(void);
  std::function<std::shared_ptr<void>(const void*)> copy;  ///< nullptr: a default-made struct
  std::function<void(FieldReader&, void*)> read;
  std::function<void(FieldWriter&, void*)> write;
  /// The free body the task moves (a struct's `object` field), for the plant to track; may be
  /// empty.
  std::function<std::string(const void*)> object;
};

/// A task kind's own config section (`task.<kind>`), type-erased so that the `task` section can
/// hold the section of any registered kind; copies are deep. Empty for kinds without one (walk).
class TaskSection {
 public:
  TaskSection() = default;
  TaskSection(const TaskSection& o) { *this = o; }
  TaskSection& operator=(const TaskSection& o);

  /// Makes this the default section of `kind` unless it already is that kind's (then it keeps
  /// its values); empty for a kind without a section.
  void Bind(const std::string& kind);
  explicit operator bool() const { return static_cast<bool>(value_); }
  /// The section's `object` field ("" if it has none).
  std::string object() const { return value_ && type_.object ? type_.object(value_.get()) : ""; }
  /// The section as its struct; nullptr if it is empty or of another type.
  template <class C>
  const C* get() const {
    return value_ && type_.type == typeid(C) ? static_cast<const C*>(value_.get()) : nullptr;
  }

  template <class V>
  friend void Visit(V& v, TaskSection& s) {
    if constexpr (std::is_same_v<V, FieldReader>)
      s.type_.read(v, s.value_.get());
    else
      s.type_.write(v, s.value_.get());
  }

 private:
  std::string kind_;
  TaskSectionType type_;
  std::shared_ptr<void> value_;
};

/// What a task factory is given: the planner model and the config's task and robot sections.
struct TaskSetup {
  const mjModel* model = nullptr;          ///< the planner model
  const WalkTaskConfig* config = nullptr;  ///< the `task` section
  int max_horizon = 0;  ///< the longest horizon an iteration will ask for [steps]
  const RobotConfig* robot = nullptr;
  std::string keyframe;                  ///< model.keyframe
  const TaskSection* section = nullptr;  ///< the kind's own section (`task.<kind>`), if any
};

using TaskFactory = std::function<std::unique_ptr<TaskProgram>(const TaskSetup&)>;

/// Registers `kind` (call from a namespace-scope initialiser). Returns true; a kind registered
/// twice keeps its first factory and returns false.
bool RegisterTaskKind(const std::string& kind, TaskFactory factory);

/// Registers `kind` with its own config section: a default-constructible struct C with a
/// `Visit(V&, C&)` field list, read from `task.<kind>`; the factory gets it. A string field
/// `object` in C names the free body the plant tracks and scores (as the walk's `box_body`).
template <class C>
bool RegisterTaskKind(const std::string& kind,
                      std::function<std::unique_ptr<TaskProgram>(const TaskSetup&, const C&)> make);

/// True if `kind` is registered.
bool IsTaskKind(const std::string& kind);

/// The registered kinds, sorted, comma separated (for error messages).
std::string TaskKindNames();

/// Builds a task of `kind`; throws ConfigError "field 'task.kind': ..." for an unregistered one.
std::unique_ptr<TaskProgram> MakeTask(const std::string& kind, const TaskSetup& setup);

namespace internal {
bool RegisterTaskSection(const std::string& kind, TaskSectionType type);
}  // namespace internal

template <class C>
bool RegisterTaskKind(
    const std::string& kind,
    std::function<std::unique_ptr<TaskProgram>(const TaskSetup&, const C&)> make) {
  TaskSectionType t;
  t.type = typeid(C);
  t.copy = [](const void* from) -> std::shared_ptr<void> {
    return from ? std::make_shared<C>(*static_cast<const C*>(from)) : std::make_shared<C>();
  };
  t.read = [](FieldReader& v, void* c) { Visit(v, *static_cast<C*>(c)); };
  t.write = [](FieldWriter& v, void* c) { Visit(v, *static_cast<C*>(c)); };
  if constexpr (requires(const C& c) { std::string(c.object); })
    t.object = [](const void* c) { return std::string(static_cast<const C*>(c)->object); };
  if (!internal::RegisterTaskSection(kind, t)) return false;
  return RegisterTaskKind(kind, [make](const TaskSetup& s) {
    const C* section = s.section ? s.section->template get<C>() : nullptr;
    if (!section) {  // a config built in code that never bound its section: the defaults
      const C defaults{};
      return make(s, defaults);
    }
    return make(s, *section);
  });
}

}  // namespace wbmppi
