#pragma once
/// @file
/// Where a robot lives in a MuJoCo model: root body and its free joint (a legged robot) or none
/// (a fixed base welded to the world, an arm), actuated joints in actuator order, legs and feet,
/// PD gains. Built once from the model and the config's `robot`
/// section; everything that needs a joint count, a foot or the root reads it from here.

#include <mujoco/mujoco.h>

#include <array>
#include <string>
#include <vector>

#include "wbmppi/config/fields.h"

namespace wbmppi {

/// Capacity of fixed-size per-joint and per-foot buffers (sensor samples, PD commands): robots
/// with more actuated joints or feet are rejected at setup.
inline constexpr int kMaxJoints = 32;
inline constexpr int kMaxFeet = 8;

/// Joint PD servos in front of a model's torque motors (`robot.motor_pd`): each motor becomes a
/// position actuator whose control is its joint's target angle [rad] and whose joint torque is
/// kp (u - q) - kd qdot, limited to the motor's own torque range (gain * ctrlrange * gear). Applied
/// to the planner's and the plant's model alike, like the servo loop inside a real robot's drives.
/// The gains are lists (one value for every motor, or one per actuator, actuator order) or rules
/// read from the model: kp = kp_per_gear * the motor's gear, kd = kd_per_kp * kp. Each gain takes
/// either its list or its rule; kp and kd are both given or both not (off).
struct MotorPdConfig {
  std::vector<double> kp;  ///< [N m/rad]
  std::vector<double> kd;  ///< [N m s/rad]
  /// > 0: kp of each motor = this * its gear [N m/rad per unit of gear], instead of the kp list.
  /// A motor's gear is its torque at full control, so one value gives every joint the same
  /// stiffness relative to its strength.
  double kp_per_gear = 0;
  double kd_per_kp = 0;  ///< > 0: kd of each motor = this * its kp [s], instead of the kd list
};

template <class V>
void Visit(V& v, MotorPdConfig& c) {
  v.Doubles("kp", c.kp, 0, kMaxJoints, 0.0, 1e6);
  v.Doubles("kd", c.kd, 0, kMaxJoints, 0.0, 1e6);
  v.Double("kp_per_gear", c.kp_per_gear, 0.0, 1e4);
  v.Double("kd_per_kp", c.kd_per_kp, 0.0, 10.0);
  if (!c.kp.empty() && c.kp_per_gear > 0)
    v.Fail("kp_per_gear", "is allowed only without a kp list (set kp_per_gear 0 to use the list)");
  if (!c.kd.empty() && c.kd_per_kp > 0)
    v.Fail("kd_per_kp", "is allowed only without a kd list (set kd_per_kp 0 to use the list)");
  const bool kp = !c.kp.empty() || c.kp_per_gear > 0, kd = !c.kd.empty() || c.kd_per_kp > 0;
  if (kp != kd)
    v.Fail(kp ? "kd" : "kp", std::string("is missing: kp (or kp_per_gear) and kd (or kd_per_kp) ") +
                                 "are given together or not at all");
  if (!c.kp.empty() && !c.kd.empty() && c.kp.size() != c.kd.size())
    v.Fail("kd", "has " + std::to_string(c.kd.size()) + " entries; allowed as many as kp (" +
                     std::to_string(c.kp.size()) + ")");
}

/// The `robot` section of a config. Empty fields are derived from the model (rules below).
struct RobotConfig {
  /// Body with the robot's free joint, or (a fixed base) a body welded to the world. "": the body
  /// of the model's first free joint whose subtree has actuated joints (a free object has none),
  /// or without one the world's child that carries the first actuator's joint, if it is welded.
  std::string root_body;
  /// Foot geoms, one per leg, in leg order. Empty: on a floating base, in every leaf body of the
  /// root's subtree (tree order), the geom farthest from the body's origin; a fixed base, none.
  std::vector<std::string> feet;
  MotorPdConfig motor_pd;
};

template <class V>
void Visit(V& v, RobotConfig& c) {
  v.String("root_body", c.root_body);
  v.Strings("feet", c.feet, 0, kMaxFeet);
  v.Struct("motor_pd", c.motor_pd);
}

/// Puts the joint PD servos of `pd` in front of the model's motors (MotorPdConfig) and sets every
/// keyframe's ctrl of those actuators to its joint angle. Does nothing when `pd` is empty. Throws
/// ConfigError "field 'robot.motor_pd...'" for a list of the wrong length or an actuator that is
/// not a motor on a hinge or slide joint.
void ApplyMotorPd(mjModel* m, const MotorPdConfig& pd);

/// The joint-space servo gains of actuator i (joint transmission): kp [N m/rad] = gain * gear, kd
/// [N m s/rad] = the joint's damping minus the velocity bias * gear^2. A position servo (MuJoCo's
/// affine bias with a position term) has kp > 0; a plain motor reports its torque per control.
void ActuatorServoGains(const mjModel* m, int i, double* kp, double* kd);
/// True if actuator i is a position servo (an affine bias with a position term).
bool ActuatorIsServo(const mjModel* m, int i);

/// One leg: the chain of bodies from below the root to the foot's body, and its actuators.
struct LegDescription {
  std::string name;  ///< the foot geom's name (or "leg<i>" if the geom is unnamed)
  int foot_geom = -1;
  std::vector<int> bodies;     ///< from the root's child down to the foot's body
  std::vector<int> actuators;  ///< actuators driving joints of those bodies, root side first
};

/// Addresses and gains read once from a model. Copyable; setup only.
struct RobotDescription {
  int root_body = -1;
  std::string root_name;  ///< the root body's name ("" if unnamed)
  /// The root's free joint and its qpos (position 3, quaternion 4) and qvel (linear 3, angular 3)
  /// addresses; all -1 on a fixed base (floating() false).
  int root_joint = -1;
  int root_qpos = -1;
  int root_dof = -1;
  /// Per actuator (actuator order): its joint, qpos and dof addresses, model PD gains.
  std::vector<int> joint, joint_qpos, joint_dof;
  std::vector<double> kp;  ///< position servo gain in joint torque [N m/rad] (gainprm[0] * gear)
  /// The joint's damping plus the servo's velocity gain in joint torque [N m s/rad]
  std::vector<double> kd;
  /// Position servo (affine bias -kp q, ctrl = joint target) or torque motor (no bias).
  std::vector<bool> servo;
  /// Motors: joint torque per unit of ctrl, gain * gear [N m]; servos: 0.
  std::vector<double> torque_per_ctrl;
  std::vector<LegDescription> legs;
  /// A free body named `object` (e.g. the scene's box), or a planar one (slides along x and y
  /// first: a reduced planner model's box, scene.h): qpos/qvel addresses, -1 if none.
  int object_qpos = -1, object_dof = -1;
  /// Position coordinates the object's qpos and qvel start with: x, y, z (free) or x, y (planar).
  int object_coords = 0;

  /// True if the root is a free body (a legged robot); false for a base welded to the world.
  bool floating() const { return root_joint >= 0; }
  /// Throws ConfigError "<who>: <what> needs a floating base; the robot's root body '<name>' is
  /// welded to the world" unless floating().
  void RequireFloating(const std::string& who, const std::string& what) const;
  int joints() const { return static_cast<int>(joint.size()); }
  int feet() const { return static_cast<int>(legs.size()); }
  /// The legs' foot geoms, in leg order.
  std::vector<int> foot_geoms() const {
    std::vector<int> g;
    for (const LegDescription& leg : legs) g.push_back(leg.foot_geom);
    return g;
  }

  /// Reads the description. Every actuator must drive a hinge or slide joint (position servos or
  /// torque motors). Throws ConfigError "<who>: ..." naming what the model lacks or has too many
  /// of, and listing what it does have.
  static RobotDescription FromModel(const mjModel* m, const RobotConfig& config,
                                    const std::string& who, const std::string& object = "box");
};

/// How many of body `body`'s first qpos (and qvel) are its world position: 3 (x, y, z) for a free
/// body, 2 (x, y) for a planar one (a child of the world at its origin whose first two joints slide
/// along world x and y from references 0: scene.h's planar box), 0 otherwise.
int WorldPositionCoords(const mjModel* m, int body);

}  // namespace wbmppi
