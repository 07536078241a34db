#pragma once
/// @file
/// What the closed loop needs from a task besides the planner's stage cost: observe the state,
/// advance phases, the current goal, live edits, and the inputs of scoring.

#include <array>
#include <string>
#include <vector>

#include "wbmppi/task/goal_sequence.h"
#include "wbmppi/task/task.h"

namespace wbmppi {

/// What a run is scored against (RunMonitor): fixed when the task is built.
struct ScoringTargets {
  std::array<double, 2> final_goal{};  ///< the last phase's goal, horizontal (x, y) [m]
  std::array<double, 2> box_target{};  ///< where the object should go (x, y) [m]
  int phases = 1;                      ///< number of goal phases
};

/// A task program is owned by the planning thread (the planner thread, or the synchronous loop):
/// Observe() once per control step before the planner's Iterate(), everything else between
/// iterations. The planner only sees cost(). Nothing here may be called concurrently with an
/// iteration.
class TaskProgram {
 public:
  virtual ~TaskProgram() = default;

  /// The cost the planner minimises (prepared and scored during Iterate()).
  virtual Task& cost() = 0;

  /// Advances the goal phases from an observed state (qpos of the planner model) at time t [s].
  virtual void Observe(const double* qpos, double t) = 0;
  /// The current goal position (world, m) for an observed state (qpos of the planner model).
  virtual std::array<double, 3> Goal(const double* qpos) const = 0;

  /// Goal phases: the active one, how many were completed, and live edits of them.
  virtual const GoalSequence& goals() const = 0;
  virtual GoalSequence& mutable_goals() = 0;

  /// Cost terms by name and their weights; SetCostWeight() returns false (and changes nothing)
  /// for an unknown term or a weight that is negative or not finite.
  virtual std::vector<std::string> cost_term_names() const = 0;
  virtual double cost_weight(int term) const = 0;
  virtual bool SetCostWeight(int term, double weight) = 0;

  virtual ScoringTargets scoring() const = 0;
};

}  // namespace wbmppi
