#pragma once
/// @file
/// A sequence of goal phases: where to go, how fast, with which gait, and when a phase is done.

#include <array>
#include <cmath>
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

/// Where a phase's goal position comes from.
enum class GoalTarget {
  kFixed,  ///< `position`
  kBox,  ///< the box centre (x, y) as observed, moved back by `box_offset` along the push direction
         ///< (box -> box target) and left of it by `box_lateral`, at `position` z. Offset 0: walk
         ///< into the box (paper); > 0: an approach point behind the box
  kHold,  ///< the root position (x, y) when the phase began, at `position` z (stay where you are)
};

inline const EnumNames<GoalTarget>& GoalTargetNames() {
  static const EnumNames<GoalTarget> names = {
      {"fixed", GoalTarget::kFixed}, {"box", GoalTarget::kBox}, {"hold", GoalTarget::kHold}};
  return names;
}

/// What the root's yaw reference faces.
enum class Facing {
  kGoal,     ///< the phase goal (while farther than task.face_goal_distance)
  kPush,     ///< along the line from the box to the box target: the direction to push in
  kHeading,  ///< the phase's `heading`, a fixed direction in the world (a turn on the spot)
};

inline const EnumNames<Facing>& FacingNames() {
  static const EnumNames<Facing> names = {
      {"goal", Facing::kGoal}, {"push", Facing::kPush}, {"heading", Facing::kHeading}};
  return names;
}

/// Which distance ends a phase.
enum class DoneWhen {
  kRobot,  ///< the root within `threshold` of the phase goal (horizontal)
  kBox,    ///< the box within `threshold` of the box target (horizontal)
};

inline const EnumNames<DoneWhen>& DoneWhenNames() {
  static const EnumNames<DoneWhen> names = {{"robot", DoneWhen::kRobot}, {"box", DoneWhen::kBox}};
  return names;
}

/// One phase. It is reached when its `done_when` distance falls below `threshold`; `dwell_s` after
/// that the next phase starts. The last phase never ends.
struct GoalPhase {
  std::vector<double> position = {0.0, 0.0, 0.27};  ///< root goal in the world [m]
  GoalTarget target = GoalTarget::kFixed;
  Facing face = Facing::kGoal;
  double speed = 0.0;  ///< commanded forward speed [m/s]
  GaitKind gait = GaitKind::kStand;
  double threshold = 0.2;  ///< reach radius [m]
  double dwell_s = 0.0;    ///< time to stay after reaching [s]
  /// The done distance must stay below threshold this long without a break before the phase
  /// counts as reached [s] (0: at once). A rolling ball that passes through its goal is not there.
  double settle_s = 0.0;
  DoneWhen done_when = DoneWhen::kRobot;
  double box_weight = 1.0;  ///< scale on box cost terms in this phase (0 drops them)
  double box_offset = 0.0;  ///< see GoalTarget::kBox [m]
  /// GoalTarget::kBox: the goal moved this far to the left of the push direction [m] (negative:
  /// right), e.g. to put the box in front of one leg rather than under the body.
  double box_lateral = 0.0;
  /// Box-target phases after another: go back to the phase before (its approach point) while the
  /// root is not at least this far behind the box along the push direction, or is farther than
  /// this from the line it should be on (the push line through the box, moved by box_lateral)
  /// [m]; 0 = never. A dribble's push that lost the ball (it rolled aside, or the robot went past
  /// it) walks around to behind it again.
  double realign_distance = 0.0;
  /// done_when: box phases: while the object is within `threshold` of its target but not yet
  /// settled (settle_s), the goal is where the root was when it came within, and the commanded
  /// speed is 0: the robot stops pushing an object that is arriving instead of kicking it past.
  bool settle_hold = false;
  /// face: heading: the root's yaw reference, counter-clockwise from the world's x axis [deg].
  double heading = 0.0;
  /// face: heading: the phase counts as reached only while the root's yaw is also within this of
  /// `heading` [deg], as well as within `threshold` of its goal.
  double heading_threshold = 10.0;
  double heading_rad() const { return heading * M_PI / 180; }  ///< `heading` [rad]
};

template <class V>
void Visit(V& v, GoalPhase& p) {
  v.Doubles("position", p.position, 3, 3, -1e4, 1e4);
  v.Enum("target", p.target, GoalTargetNames());
  v.Enum("face", p.face, FacingNames());
  v.Double("speed", p.speed, 0.0, 3.0);
  v.Enum("gait", p.gait, GaitKindNames());
  v.Double("threshold", p.threshold, 1e-3, 100.0);
  v.Double("dwell_s", p.dwell_s, 0.0, 1e6);
  v.Double("settle_s", p.settle_s, 0.0, 1e6);
  v.Enum("done_when", p.done_when, DoneWhenNames());
  v.Double("box_weight", p.box_weight, 0.0, 1e6);
  v.Double("box_offset", p.box_offset, -100.0, 100.0);
  v.Double("box_lateral", p.box_lateral, -100.0, 100.0);
  v.Double("realign_distance", p.realign_distance, 0.0, 100.0);
  if (p.realign_distance > 0 && p.target != GoalTarget::kBox)
    v.Fail("realign_distance", "applies only to a phase with target: box");
  v.Bool("settle_hold", p.settle_hold);
  if (p.settle_hold && p.done_when != DoneWhen::kBox)
    v.Fail("settle_hold", "applies only to a phase with done_when: box");
  v.Double("heading", p.heading, -360.0, 360.0);
  v.Double("heading_threshold", p.heading_threshold, 0.1, 180.0);
  if (p.face != Facing::kHeading && (p.heading != 0.0 || p.heading_threshold != 10.0))
    v.Fail(p.heading != 0.0 ? "heading" : "heading_threshold",
           "applies only to a phase with face: heading");
  if (p.face == Facing::kHeading && p.done_when != DoneWhen::kRobot)
    v.Fail("face", "'heading' needs done_when: robot (the turn is the robot's to finish)");
}

/// Tracks which phase is active. Single-threaded; called once per control step with the observed
/// state.
class GoalSequence {
 public:
  /// @param phases at least one phase (the first without realign_distance). @param box_target where
  /// the box should go (x, y) [m].
  GoalSequence(std::vector<GoalPhase> phases, std::array<double, 2> box_target = {0, 0});

  /// Advances phases given the observed root pose (x, y, z, then its quaternion w, x, y, z: read
  /// only by a phase with face: heading) and box position (x, y, z; nullptr if the scene has no
  /// box) at time t [s].
  void Update(const double* root, const double* box, double t);

  /// The current phase's goal position for the given observation.
  std::array<double, 3> Goal(const double* box) const;

  const GoalPhase& current() const { return phases_[index_]; }
  int index() const { return index_; }
  /// Phases whose completion condition has been met (the current one included once reached).
  int completed() const { return index_ + (reached_time_ >= 0 ? 1 : 0); }
  /// The last phase's `position` (the final goal of fixed-target sequences).
  const std::vector<double>& final_position() const { return phases_.back().position; }
  int size() const { return static_cast<int>(phases_.size()); }
  const std::vector<GoalPhase>& phases() const { return phases_; }
  /// Live edits (the planning thread, between iterations): make phase `index` current (clamped),
  /// not yet reached; move phase `index`'s position in x, y [m] (its reach is re-checked).
  void Jump(int index);
  void SetPosition(int index, double x, double y);
  /// A navigation goal (RViz's "2D Goal Pose"): walk to x, y [m] and stand there. The walking
  /// phase nearest the current one (the first at or after it, else the last before it) becomes
  /// current, and it and every later fixed-target phase move to x, y. Without a walking phase,
  /// only the positions move.
  void Navigate(double x, double y);

  /// True if any phase needs the box (box target or box completion).
  bool uses_box() const;
  /// True while the current phase holds for its object to settle (GoalPhase::settle_hold).
  bool holding_to_settle() const {
    return current().settle_hold && within_since_ >= 0 && reached_time_ < 0;
  }

 private:
  double DoneDistance(const double* root, const double* box) const;
  bool LostTheBox(const double* root, const double* box) const;  // realign_distance

  std::vector<GoalPhase> phases_;
  std::array<double, 2> box_target_;
  int index_ = 0;
  double reached_time_ = -1;            // time the current phase was first reached, -1 if not yet
  double within_since_ = -1;            // start of the current stretch within threshold (settle_s)
  std::array<double, 2> hold_{0, 0};    // root xy when the current phase began
  std::array<double, 2> settle_{0, 0};  // root xy when the object came within (settle_hold)
  bool started_ = false;
};

}  // namespace wbmppi
