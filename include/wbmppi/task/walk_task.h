#pragma once
/// @file
/// The walk task (paper eq. 3): track a goal pose, a body-velocity reference and a gait's joint
/// targets; with box terms, push a box to a target or climb it; with the terrain probe, walk
/// over steps and rough ground. Composed of term sets (body, legs, box) and the probe.

#include <mujoco/mujoco.h>

#include <array>
#include <optional>
#include <vector>

#include "wbmppi/robot/robot_description.h"
#include "wbmppi/task/body_terms.h"
#include "wbmppi/task/box_terms.h"
#include "wbmppi/task/gait.h"
#include "wbmppi/task/goal_sequence.h"
#include "wbmppi/task/leg_terms.h"
#include "wbmppi/task/task.h"
#include "wbmppi/task/task_program.h"
#include "wbmppi/task/task_registry.h"
#include "wbmppi/task/terrain_probe.h"
#include "wbmppi/task/walk_residual.h"

namespace wbmppi {

/// Where the orientation residual's pitch reference comes from.
enum class PitchReference {
  kGoal,     ///< minus the elevation angle from the root to the goal (paper code)
  kTerrain,  ///< the ground's slope under the legs: front vs rear ground heights under the thighs
             ///< over their spacing (needs gait.terrain_aware); the stance depths then place each
             ///< thigh where the pitched root puts it
};

inline const EnumNames<PitchReference>& PitchReferenceNames() {
  static const EnumNames<PitchReference> names = {{"goal", PitchReference::kGoal},
                                                  {"terrain", PitchReference::kTerrain}};
  return names;
}

/// The `task` section, tagged by `kind`: a kind registered with its own section (task_registry.h)
/// has only `kind` and that section, `task.<kind>`; `walk` (the default) and the kinds registered
/// without one have the fields below (docs/TASKS.md).
struct WalkTaskConfig {
  std::string kind = "walk";  ///< a registered task kind (task_registry.h)
  TaskSection section;        ///< a kind's own fields (`task.<kind>`); empty for walk's family
  GaitConfig gait;
  std::vector<WalkCostTerm> costs = DefaultCosts();
  std::vector<GoalPhase> goals = {GoalPhase{}};
  double face_goal_distance =
      0.1;                 ///< face the goal while farther than this [m]; else hold the yaw
  double max_pitch = 0.5;  ///< |pitch reference| limit [rad]
  /// Stand phases hold the yaw they start with instead of turning to face a goal farther than
  /// face_goal_distance (a standing robot cannot walk to it; turning only moves it further).
  bool stand_holds_yaw = false;
  /// Trot phases command a velocity toward the goal in the root's frame instead of the commanded
  /// speed along the heading: its forward part drives the gait's stride and forward_velocity,
  /// its part to the left the gait's lateral stepping (gait.lateral_feedback's, which needs a
  /// roll hinge per leg) and body_velocity's lateral target. A robot inside face_goal_distance,
  /// which holds its heading there, then steps back or sideways to a goal it passed, where it
  /// would walk on along its heading. Off (the paper's): the speed along the heading.
  bool step_toward_goal = false;
  PitchReference pitch_reference = PitchReference::kGoal;
  /// Commanded speed ramps down linearly inside this distance to the goal [m] (0 = constant speed),
  /// so the Raibert stride shrinks to trotting in place at the goal.
  double slowdown_distance = 0.3;
  /// In a phase with done_when: box, the commanded speed also ramps down linearly as the object
  /// comes within this distance of its target [m] (0 = off): the push arrives instead of kicking
  /// the object past its target.
  double object_slowdown_distance = 0.0;
  /// The object's horizontal deceleration while it rolls or slides free [m/s^2], for the
  /// box_rest_position term (which needs it > 0). A solid ball of radius r with rolling friction
  /// mu_r: 5/7 mu_r g / r; a box sliding with friction mu: mu g.
  double object_deceleration = 0.0;
  std::string box_body = "box";                 ///< free body the box terms and phases refer to
  std::vector<double> box_target = {2.0, 0.0};  ///< where the box should go (x, y) [m]

  /// The free body the task moves: the section's `object` for a kind with one, else box_body.
  std::string object_body() const { return section ? section.object() : box_body; }

  /// The paper code's walk weights (the README's Configuration section lists them).
  static std::vector<WalkCostTerm> DefaultCosts();
};

template <class V>
void Visit(V& v, WalkTaskConfig& c) {
  v.String("kind", c.kind);
  if (!IsTaskKind(c.kind))
    v.Fail("kind",
           "'" + c.kind + "' is not a registered task kind; registered: " + TaskKindNames());
  c.section.Bind(c.kind);
  if (c.section) {  // a kind with its own section has only that
    v.Struct(c.kind.c_str(), c.section);
    return;
  }
  v.Struct("gait", c.gait);
  v.List("costs", c.costs, 1);
  v.List("goals", c.goals, 1);
  v.Double("face_goal_distance", c.face_goal_distance, 0.0, 100.0);
  v.Double("max_pitch", c.max_pitch, 0.0, 1.5);
  v.Bool("stand_holds_yaw", c.stand_holds_yaw);
  v.Bool("step_toward_goal", c.step_toward_goal);
  v.Enum("pitch_reference", c.pitch_reference, PitchReferenceNames());
  if (c.pitch_reference == PitchReference::kTerrain && !c.gait.terrain_aware)
    v.Fail("pitch_reference", "is 'terrain', which needs gait.terrain_aware: true");
  v.Double("slowdown_distance", c.slowdown_distance, 0.0, 100.0);
  v.Double("object_slowdown_distance", c.object_slowdown_distance, 0.0, 100.0);
  v.Double("object_deceleration", c.object_deceleration, 0.0, 1000.0);
  v.String("box_body", c.box_body);
  v.Doubles("box_target", c.box_target, 2, 2, -1e4, 1e4);
}

/// Walk task over a legged robot (RobotDescription: a free root body, actuated hinge or slide
/// joints driven by position servos or torque motors, feet). Trot phases need a robot that can
/// trot (ResolveGait); stand phases and every term work on any robot. It owns the goal phases and
/// composes the term sets: body terms (root pose and velocity), leg terms (joints against the gait
/// reference), box terms (only when a cost term or a phase uses the box) and the terrain probe
/// (only with gait.terrain_aware). StageCost() sums the configured terms in their config order.
class WalkTask : public Task, public TaskProgram {
 public:
  /// @param model the planner model (names and joint addresses are looked up once).
  /// @param max_horizon the longest horizon BeginIteration will be asked for.
  /// @param keyframe the model's keyframe that gait fields left to the model read (ResolveGait).
  /// Throws ConfigError if the robot description has no free root, a trot phase is asked of a
  /// robot that cannot trot, a term does not fit the robot, or the gait cannot be resolved.
  WalkTask(const mjModel* model, const WalkTaskConfig& config, int max_horizon,
           const RobotConfig& robot = RobotConfig{}, const std::string& keyframe = "home");

  // TaskProgram: the loop's side.
  Task& cost() override { return *this; }
  void Observe(const double* qpos, double t) override {
    goals_.Update(qpos + root_qpos_, BoxPose(qpos), t);
  }
  std::array<double, 3> Goal(const double* qpos) const override {
    return goals_.Goal(BoxPose(qpos));
  }
  const GoalSequence& goals() const override { return goals_; }
  GoalSequence& mutable_goals() override { return goals_; }
  std::vector<std::string> cost_term_names() const override;
  double cost_weight(int term) const override { return config_.costs.at(term).weight; }
  bool SetCostWeight(int term, double weight) override;
  ScoringTargets scoring() const override;

  void BeginIteration(const mjModel* model, const mjData* start, double t0, int horizon,
                      double dt) override;
  double StageCost(const mjModel* model, const mjData* data, int step) const override;
  /// The gait's joint targets, where every actuator is a position servo (or a motor behind
  /// robot.motor_pd).
  bool has_reference_controls() const override { return legs_.controls_are_targets(); }
  void ReferenceControl(int step, double* u) const override;

  /// Joint-target reference of the current phase at time t [s] for forward speed v [m/s].
  JointTargets Reference(double t, double v) const;

  /// Per-leg stance depth offsets [m] of the last iteration (0 unless gait.terrain_aware).
  const std::array<double, kMaxFeet>& depth_offsets() const {
    return terrain_ ? terrain_->depth_offsets() : kNoOffsets;
  }
  /// Ground slope pitch [rad] under the legs in the last iteration (positive = nose down, as a
  /// rotation about the root's y axis; 0 unless gait.terrain_aware).
  double terrain_pitch() const { return terrain_ ? terrain_->pitch() : 0.0; }

  /// Commanded forward speed [m/s] of the current phase at horizontal distance `distance` [m] to
  /// its goal and `object_distance` [m] of the object to its target (object_slowdown_distance).
  double CommandedSpeed(double distance, double object_distance = kInf) const;

  const WalkTaskConfig& config() const { return config_; }
  const TrotGait& gait() const { return legs_.gait(); }
  /// The gait's timing config (leg geometry and pose: gait().model()).
  const GaitConfig& gait_config() const { return legs_.gait().config(); }
  /// Orientation reference (w, x, y, z) used in the last iteration.
  const std::array<double, 4>& attitude_reference() const { return body_.attitude_reference(); }

 private:
  WalkTask(const mjModel* model, const WalkTaskConfig& config, int max_horizon,
           const RobotDescription& robot, const std::string& keyframe);
  static constexpr std::array<double, kMaxFeet> kNoOffsets{};
  const double* BoxPose(const double* qpos) const { return box_ ? box_->Pose(qpos) : nullptr; }
  /// Marks the cost terms that count in the current goal phase (their `phases`).
  void SelectPhaseTerms();
  int Residual(WalkResidual kind, const mjData* d, int step, double* r) const;

  WalkTaskConfig config_;
  GoalSequence goals_;
  int root_qpos_ = 0;
  int root_dof_ = 0;
  BodyTerms body_;
  LegTerms legs_;
  std::optional<BoxTerms> box_;          // only if a term or a phase uses the box
  std::optional<TerrainProbe> terrain_;  // only with gait.terrain_aware
  std::vector<int> term_site_;           // per cost term: its site id, -1 for non-site residuals
  std::vector<TermSet> term_set_;        // per cost term: TermSetOf(residual)
  std::vector<char> term_on_;            // per cost term: whether it counts in the current phase
  double root_pitch_ = 0;                // measured root pitch at the iteration start [rad]
  double lateral_ = 0;                   // lateral stepping speed of the iteration [m/s]
  double yaw_rate_ = 0;                  // turning rate of the iteration's steps [rad/s]
};

}  // namespace wbmppi
