#pragma once
/// @file
/// The manipulation task (`task.kind: manipulation`): an effector site and at most one free object
/// on a surface; terms that push the object to a horizontal target from behind, turn it to a
/// target orientation, or reach a point with the effector, with joint regularisers. It reads no
/// root pose, so it suits a fixed-base arm as well as a floating robot. Its fields are its own
/// config section, `task.manipulation`, registered with the kind (task_registry.h).

#include <mujoco/mujoco.h>

#include <array>
#include <string>
#include <vector>

#include "wbmppi/robot/robot_description.h"
#include "wbmppi/task/cost_term.h"
#include "wbmppi/task/goal_sequence.h"
#include "wbmppi/task/task.h"
#include "wbmppi/task/task_program.h"
#include "wbmppi/task/task_registry.h"

namespace wbmppi {

/// Residuals of the manipulation task. Dimensions in brackets. Positions come from MuJoCo's last
/// position pass (a rollout step's start state).
enum class ManipulationResidual {
  kObjectPosition,     ///< [2] object centre - its target, horizontal (world, m)
  kObjectVelocity,     ///< [2] the object's horizontal velocity (world, m/s): arrive, not fling
  kObjectOrientation,  ///< [3] the object's rotation from the term's `target` quaternion (w, x,
                       ///< y, z), as a rotation vector (world, rad)
  kPushPoint,  ///< [3] effector - the push point: `standoff` behind the object's centre on the line
               ///< from its target through it (fixed for an iteration from its start state), at
               ///< the object's centre height (world, m)
  kEffectorPosition,  ///< [3] effector - the term's `target` (world, or in the frame of the term's
                      ///< `site`) (m): a reach
  kPosture,           ///< [joints] joint angles - the keyframe's (rad)
  kJointVelocity,     ///< [joints] (rad/s)
  kEffort,            ///< [joints] actuator force x gear: joint torque (N m)
};

inline const EnumNames<ManipulationResidual>& ManipulationResidualNames() {
  static const EnumNames<ManipulationResidual> names = {
      {"object_position", ManipulationResidual::kObjectPosition},
      {"object_velocity", ManipulationResidual::kObjectVelocity},
      {"object_orientation", ManipulationResidual::kObjectOrientation},
      {"push_point", ManipulationResidual::kPushPoint},
      {"effector_position", ManipulationResidual::kEffectorPosition},
      {"posture", ManipulationResidual::kPosture},
      {"joint_velocity", ManipulationResidual::kJointVelocity},
      {"effort", ManipulationResidual::kEffort}};
  return names;
}

/// Dimension of a residual on a robot with `joints` actuated joints.
int ManipulationResidualSize(ManipulationResidual r, int joints);
/// True for the residuals that need the object.
bool UsesObject(ManipulationResidual r);

using ManipulationCostTerm = CostTermConfig<ManipulationResidual>;

/// Which term fields a residual takes: `body` (an object term's object), `site` (a reach's frame),
/// and how many `target` values (`target_min`: 0 where a default applies).
struct ManipulationTermFields {
  bool body = false, site = false;
  std::size_t target_min = 0, target_max = 0;
};
ManipulationTermFields ManipulationTermFieldsOf(ManipulationResidual r);

template <class V>
void Visit(V& v, ManipulationCostTerm& c) {
  v.Enum("residual", c.residual, ManipulationResidualNames());
  v.Enum("norm", c.norm, NormNames());
  v.Double("weight", c.weight, 0.0, 1e12);
  v.Doubles("scale", c.scale, 0, kMaxJoints, 0.0, 1e12);
  v.Double("delta", c.delta, 1e-9, 1e6);
  v.String("body", c.body);
  v.String("site", c.site);
  v.Doubles("target", c.target, 0, 4, -1e4, 1e4);
  const ManipulationTermFields f = ManipulationTermFieldsOf(c.residual);
  if (!f.body && !c.body.empty()) v.Fail("body", "applies only to the object terms");
  if (!f.site && !c.site.empty()) v.Fail("site", "applies only to effector_position");
  if (c.target.size() != f.target_max && (c.target.size() != f.target_min))
    v.Fail("target",
           "has " + std::to_string(c.target.size()) + " entries; allowed " +
               (f.target_min != f.target_max ? std::to_string(f.target_min) + " or " : "") +
               std::to_string(f.target_max) + " for this residual");
  if (c.residual == ManipulationResidual::kObjectOrientation &&
      !(c.target[0] * c.target[0] + c.target[1] * c.target[1] + c.target[2] * c.target[2] +
            c.target[3] * c.target[3] >
        1e-12))
    v.Fail("target", "is a zero quaternion (w, x, y, z)");
}

/// The `task.manipulation` section.
struct ManipulationTaskConfig {
  std::string effector;  ///< the effector's MJCF site (required)
  /// The free body to move ("" = none): the object terms' default (a term's `body` names another,
  /// with its own `target`), the one phase's and the plant's object.
  std::string object;
  std::vector<double> target = {0.5, 0.0};  ///< where `object` should go (x, y, world) [m]
  double standoff = 0.05;  ///< push point's distance behind the object's centre [m]
  /// The task's one phase counts as reached once the object is within this of `target` [m].
  double threshold = 0.03;
  std::vector<ManipulationCostTerm> costs = DefaultCosts();

  /// Push the object to its target: object_position, push_point, posture, joint_velocity.
  static std::vector<ManipulationCostTerm> DefaultCosts();
};

template <class V>
void Visit(V& v, ManipulationTaskConfig& c) {
  v.String("effector", c.effector);
  v.String("object", c.object);
  v.Doubles("target", c.target, 2, 2, -1e4, 1e4);
  v.Double("standoff", c.standoff, 0.0, 10.0);
  v.Double("threshold", c.threshold, 1e-4, 100.0);
  v.List("costs", c.costs, 1);
}

/// The manipulation task over any robot the RobotDescription reads (fixed or floating base).
class ManipulationTask : public Task, public TaskProgram {
 public:
  /// Throws ConfigError "field 'task.manipulation....'" for a missing effector or site, an object
  /// that is not a free body of the model, an object term without an object, or a scale of the
  /// wrong length; the keyframe `keyframe` (if the model has it) gives the posture reference.
  ManipulationTask(const mjModel* model, const ManipulationTaskConfig& config,
                   const RobotConfig& robot, const std::string& keyframe);

  // TaskProgram
  Task& cost() override { return *this; }
  void Observe(const double* qpos, double t) override;
  std::array<double, 3> Goal(const double* qpos) const override;
  const GoalSequence& goals() const override { return goals_; }
  GoalSequence& mutable_goals() override { return goals_; }
  std::vector<std::string> cost_term_names() const override;
  double cost_weight(int term) const override { return config_.costs.at(term).weight; }
  bool SetCostWeight(int term, double weight) override;
  ScoringTargets scoring() const override;

  // Task
  void BeginIteration(const mjModel* model, const mjData* start, double t0, int horizon,
                      double dt) override;
  double StageCost(const mjModel* model, const mjData* data, int step) const override;

  /// Residual of cost term `term` for state d into r (size ManipulationResidualSize); returns its
  /// size.
  int Residual(int term, const mjData* d, double* r) const;
  /// The push direction of cost term `term` (unit, horizontal: from its object toward its target)
  /// in the last iteration.
  const std::array<double, 2>& push_direction(int term) const { return terms_.at(term).push_dir; }

 private:
  ManipulationTaskConfig config_;
  RobotDescription robot_;
  GoalSequence goals_;
  // What a cost term acts on, resolved at setup.
  struct TermState {
    int qpos = -1, dof = -1;               // its object's free joint
    std::array<double, 2> target{};        // its object's target (x, y)
    std::array<double, 2> push_dir{1, 0};  // unit, horizontal; updated per iteration
    int frame = -1;                        // effector_position: the target's frame site
  };
  std::vector<TermState> terms_;
  int effector_ = -1;                       // site
  int object_qpos_ = -1, object_dof_ = -1;  // the section's object's free joint
  std::vector<double> home_;                // posture reference, per actuator
  std::vector<double> gear_;                // per actuator
  std::array<double, 3> base_{};            // the root body's world position at the keyframe
};

}  // namespace wbmppi
