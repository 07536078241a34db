#pragma once
/// @file
/// The walk task (paper eq. 3): track a goal pose, a body-velocity reference and a gait's joint
/// targets.

#include <mujoco/mujoco.h>

#include <array>
#include <vector>

#include "wbmppi/robot/robot_description.h"
#include "wbmppi/task/cost_term.h"
#include "wbmppi/task/gait.h"
#include "wbmppi/task/goal_sequence.h"
#include "wbmppi/task/task.h"
#include "wbmppi/task/task_program.h"

namespace wbmppi {

/// Residuals of the walk task. Dimensions in brackets.
enum class WalkResidual {
  kBasePosition,   ///< [3] trunk position - goal position (world, m)
  kOrientation,    ///< [1] 1 - |<q, q_ref>|, q_ref = yaw toward the goal, pitch = -elevation to it
  kJointPosition,  ///< [kLegJoints] joint angles - gait reference u_ref(t) (rad)
  kControl,        ///< [kLegJoints] joint targets - gait reference u_ref(t) (rad)
  kJointVelocity,  ///< [kLegJoints] joint velocities (rad/s)
  kForwardVelocity,  ///< [1] body-frame forward velocity - commanded speed (m/s)
  kBodyVelocity,     ///< [5] body-frame lateral, vertical linear and the three angular velocities
  kEffort,           ///< [kLegJoints] estimated PD torque kp (u - q) - kd qdot (N m)
  kBoxPosition,  ///< [2] box centre - box target, horizontal (m); scaled by the phase's box_weight
  kPushAlignment,  ///< [1] trunk's horizontal distance from the line through the box along the push
                   ///< direction (box -> target) (m); scaled by the phase's box_weight
};

inline const EnumNames<WalkResidual>& WalkResidualNames() {
  static const EnumNames<WalkResidual> names = {
      {"base_position", WalkResidual::kBasePosition},
      {"orientation", WalkResidual::kOrientation},
      {"joint_position", WalkResidual::kJointPosition},
      {"control", WalkResidual::kControl},
      {"joint_velocity", WalkResidual::kJointVelocity},
      {"forward_velocity", WalkResidual::kForwardVelocity},
      {"body_velocity", WalkResidual::kBodyVelocity},
      {"effort", WalkResidual::kEffort},
      {"box_position", WalkResidual::kBoxPosition},
      {"push_alignment", WalkResidual::kPushAlignment}};
  return names;
}

/// Dimension of a residual.
int ResidualSize(WalkResidual r);

using WalkCostTerm = CostTermConfig<WalkResidual>;

/// Where the orientation residual's pitch reference comes from.
enum class PitchReference {
  kGoal,     ///< minus the elevation angle from the trunk to the goal (paper code)
  kTerrain,  ///< the ground's slope under the legs: front vs rear ground heights under the thighs
             ///< over their spacing (needs gait.terrain_aware); the stance depths then place each
             ///< thigh where the pitched trunk puts it
};

inline const EnumNames<PitchReference>& PitchReferenceNames() {
  static const EnumNames<PitchReference> names = {{"goal", PitchReference::kGoal},
                                                  {"terrain", PitchReference::kTerrain}};
  return names;
}

template <class V>
void Visit(V& v, WalkCostTerm& c) {
  v.Enum("residual", c.residual, WalkResidualNames());
  v.Enum("norm", c.norm, NormNames());
  v.Double("weight", c.weight, 0.0, 1e12);
  v.Doubles("scale", c.scale, 0, kLegJoints, 0.0, 1e12);
  v.Double("delta", c.delta, 1e-9, 1e6);
  const int n = ResidualSize(c.residual);
  if (!c.scale.empty() && static_cast<int>(c.scale.size()) != n)
    v.Fail("scale", "has " + std::to_string(c.scale.size()) + " entries; allowed 0 or " +
                        std::to_string(n) + " for this residual");
}

struct WalkTaskConfig {
  GaitConfig gait;
  std::vector<WalkCostTerm> costs = DefaultCosts();
  std::vector<GoalPhase> goals = {GoalPhase{}};
  double face_goal_distance =
      0.1;                 ///< face the goal while farther than this [m]; else hold the yaw
  double max_pitch = 0.5;  ///< |pitch reference| limit [rad]
  PitchReference pitch_reference = PitchReference::kGoal;
  /// Commanded speed ramps down linearly inside this distance to the goal [m] (0 = constant speed),
  /// so the Raibert stride shrinks to trotting in place at the goal.
  double slowdown_distance = 0.3;
  std::string box_body = "box";                 ///< free body the box terms and phases refer to
  std::vector<double> box_target = {2.0, 0.0};  ///< where the box should go (x, y) [m]

  /// The paper code's walk weights (FACTS F4).
  static std::vector<WalkCostTerm> DefaultCosts();
};

template <class V>
void Visit(V& v, WalkTaskConfig& c) {
  v.Struct("gait", c.gait);
  v.List("costs", c.costs, 1);
  v.List("goals", c.goals, 1);
  v.Double("face_goal_distance", c.face_goal_distance, 0.0, 100.0);
  v.Double("max_pitch", c.max_pitch, 0.0, 1.5);
  v.Enum("pitch_reference", c.pitch_reference, PitchReferenceNames());
  if (c.pitch_reference == PitchReference::kTerrain && !c.gait.terrain_aware)
    v.Fail("pitch_reference", "is 'terrain', which needs gait.terrain_aware: true");
  v.Double("slowdown_distance", c.slowdown_distance, 0.0, 100.0);
  v.String("box_body", c.box_body);
  v.Doubles("box_target", c.box_target, 2, 2, -1e4, 1e4);
}

/// Walk task over a quadruped (RobotDescription: a free root body, kLegs feet and kLegJoints joint
/// servos, one leg after another in actuator order).
class WalkTask : public Task, public TaskProgram {
 public:
  /// @param model the planner model (names and joint addresses are looked up once).
  /// @param max_horizon the longest horizon BeginIteration will be asked for.
  /// Throws ConfigError if the robot description has no free root or not the trot's legs and
  /// joint servos.
  WalkTask(const mjModel* model, const WalkTaskConfig& config, int max_horizon,
           const RobotConfig& robot = RobotConfig{});

  // TaskProgram: the loop's side.
  Task& cost() override { return *this; }
  void Observe(const double* qpos, double t) override {
    goals_.Update(qpos + root_qpos_, box_qpos_ >= 0 ? qpos + box_qpos_ : nullptr, t);
  }
  std::array<double, 3> Goal(const double* qpos) const override {
    return goals_.Goal(box_qpos_ >= 0 ? qpos + box_qpos_ : nullptr);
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

  /// Joint-target reference of the current phase at time t [s] for forward speed v [m/s].
  JointTargets Reference(double t, double v) const;

  /// Per-leg stance depth offsets [m] of the last iteration (0 unless gait.terrain_aware).
  const std::array<double, kLegs>& depth_offsets() const { return depth_offsets_; }
  /// Ground slope pitch [rad] under the legs in the last iteration (positive = nose down, as a
  /// rotation about the trunk's y axis; 0 unless gait.terrain_aware).
  double terrain_pitch() const { return terrain_pitch_; }

  /// Commanded forward speed [m/s] of the current phase at horizontal distance `distance` [m] to
  /// its goal.
  double CommandedSpeed(double distance) const;

  const WalkTaskConfig& config() const { return config_; }
  const TrotGait& gait() const { return gait_; }
  /// Orientation reference (w, x, y, z) used in the last iteration.
  const std::array<double, 4>& attitude_reference() const { return quat_ref_; }

 private:
  int Residual(WalkResidual kind, const mjData* d, int step, double* r) const;

  WalkTaskConfig config_;
  TrotGait gait_;
  GoalSequence goals_;
  int root_qpos_ = 0;
  int root_dof_ = 0;
  void UpdateDepthOffsets(const mjModel* m, const mjData* start);

  std::array<int, kLegs> thigh_body_{};
  std::array<double, kLegs> depth_offsets_{};
  double terrain_pitch_ = 0;  // ground slope under the legs [rad], nose down positive
  double trunk_pitch_ = 0;    // measured trunk pitch at the iteration start [rad]
  int box_qpos_ = -1;  // qpos address of the box's free joint, -1 if the task does not use a box
  double box_weight_ = 1;
  std::array<int, kLegJoints> joint_qpos_{};
  std::array<int, kLegJoints> joint_dof_{};
  std::array<double, kLegJoints> kp_{};
  std::array<double, kLegJoints> kd_{};
  // References prepared by BeginIteration.
  std::vector<JointTargets> uref_;  // horizon + 1 entries
  std::array<double, 3> goal_{};
  std::array<double, 4> quat_ref_{1, 0, 0, 0};
  double speed_ = 0;
  double yaw_ref_ = 0;
  bool have_yaw_ = false;
};

}  // namespace wbmppi
