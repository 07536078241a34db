#pragma once
/// @file
/// A sequence of goal phases: where to go, how fast, with which gait, and when a phase is done.

#include <string>
#include <vector>

#include "wbmppi/config/fields.h"

namespace wbmppi {

enum class GaitKind {
  kStand,  ///< u_ref = the standing pose
  kTrot,   ///< u_ref = the Raibert trot at the phase's speed
};

inline const EnumNames<GaitKind>& GaitKindNames() {
  static const EnumNames<GaitKind> names = {{"stand", GaitKind::kStand}, {"trot", GaitKind::kTrot}};
  return names;
}

/// One phase. It is reached when the trunk's horizontal distance to `position` falls below
/// `threshold`; `dwell_s` after that the next phase starts. The last phase never ends.
struct GoalPhase {
  std::vector<double> position = {0.0, 0.0, 0.27};  ///< trunk goal in the world [m]
  double speed = 0.0;                               ///< commanded forward speed [m/s]
  GaitKind gait = GaitKind::kStand;
  double threshold = 0.2;  ///< reach radius [m]
  double dwell_s = 0.0;    ///< time to stay after reaching [s]
};

template <class V>
void Visit(V& v, GoalPhase& p) {
  v.Doubles("position", p.position, 3, 3, -1e4, 1e4);
  v.Double("speed", p.speed, 0.0, 3.0);
  v.Enum("gait", p.gait, GaitKindNames());
  v.Double("threshold", p.threshold, 1e-3, 100.0);
  v.Double("dwell_s", p.dwell_s, 0.0, 1e6);
}

/// Tracks which phase is active. Single-threaded; called once per control step with the observed
/// state.
class GoalSequence {
 public:
  /// @param phases at least one phase (validated by the config reader).
  explicit GoalSequence(std::vector<GoalPhase> phases);

  /// Advances phases given the observed trunk position (x, y, z) at time t [s].
  void Update(const double* trunk_position, double t);

  const GoalPhase& current() const { return phases_[index_]; }
  int index() const { return index_; }
  int size() const { return static_cast<int>(phases_.size()); }
  const GoalPhase& final_phase() const { return phases_.back(); }
  const std::vector<GoalPhase>& phases() const { return phases_; }

  /// Horizontal distance [m] from p to phase i's goal.
  double Distance(int i, const double* p) const;

 private:
  std::vector<GoalPhase> phases_;
  int index_ = 0;
  double reached_time_ = -1;  // time the current phase was first reached, -1 if not yet
};

}  // namespace wbmppi
