#pragma once
/// @file
/// The residuals a walk-family task can weigh, by name, and their dimensions. Each residual
/// belongs to one term set: body (root pose and velocity), legs (joints against the gait
/// reference) or box (the pushed or climbed object).

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "wbmppi/task/cost_term.h"
#include "wbmppi/task/gait.h"

namespace wbmppi {

/// Residuals of the walk task. Dimensions in brackets.
enum class WalkResidual {
  kBasePosition,   ///< [3] root position - goal position (world, m)
  kOrientation,    ///< [1] 1 - |<q, q_ref>|, q_ref = yaw toward the goal, pitch = -elevation to it
  kJointPosition,  ///< [joints] joint angles - gait reference u_ref(t) (rad)
  kControl,        ///< [joints] controls - gait reference u_ref(t) (servos: rad)
  kJointVelocity,  ///< [joints] joint velocities (rad/s)
  kForwardVelocity,  ///< [1] body-frame forward velocity - commanded speed (m/s)
  kBodyVelocity,     ///< [5] body-frame lateral, vertical linear and the three angular velocities
  kEffort,       ///< [joints] joint torque: servos kp (u - q) - kd qdot (the PD estimate), motors
                 ///< gain * gear * u, in N m
  kBoxPosition,  ///< [2] box centre - box target, horizontal (m); scaled by the phase's box_weight
  kPushAlignment,  ///< [1] root's horizontal distance from the line through the box along the push
                   ///< direction (box -> target) (m); scaled by the phase's box_weight
  kUpright,  ///< [1] 1 - (world z of the root body's z axis): 0 upright, 1 on its side, 2 upside
             ///< down
  kPosture,  ///< [joints] joint angles - the standing pose (task.gait.home, default the
             ///< keyframe's) (rad)
  kComOverFeet,    ///< [2] robot centre of mass - centroid of the feet, horizontal (world, m); from
                   ///< MuJoCo's last position pass, i.e. a rollout step's start state
  kSiteHeight,     ///< [1] the term's `site` height - `target[0]` (world z, m); last position pass
  kSitePosition,   ///< [3] the term's `site` position - `target` (world, m); last position pass
  kFootClearance,  ///< [feet] each swinging foot's height above its standing height - the gait's
                   ///< swing lift at that time (m); 0 for feet in stance and in stand phases.
                   ///< Flat ground: heights are world z. Needs a robot that can trot
  kJointAcceleration,  ///< [joints] joint accelerations of the last step (rad/s^2): smoothness
  kComVelocity,        ///< [3] the robot's centre-of-mass velocity (world, m/s); last velocity pass
  kBodyPosition,     ///< [3] the term's `body` origin - `target` (world, m); last position pass (a
                     ///< hand or an object where the model has no site)
  kBoxVelocity,      ///< [2] the box's horizontal velocity - the commanded speed along the push
                     ///< direction (world, m/s); scaled by the phase's box_weight: a ball kicked
                     ///< hard or aside rolls past its goal
  kBoxRestPosition,  ///< [2] where the box comes to rest if let go now - box target, horizontal
                     ///< (m): box + v |v| / (2 a), v its horizontal velocity, a =
                     ///< task.object_deceleration; scaled by the phase's box_weight. A kick that
                     ///< would roll the object past its target costs as much as one that falls
                     ///< short
  kCapturePoint,     ///< [2] instantaneous capture point - centroid of the feet, horizontal (world,
                  ///< m): c + v sqrt(h / g), c and v the robot's centre of mass and its velocity,
                  ///< h its height above the feet's mean height, g gravity (the linear inverted
                  ///< pendulum's point to step on to stop), less speed * sqrt(h / g) along the
                  ///< reference heading, where it leads the feet at the commanded speed. Standing
                  ///< it is 0 where the robot can stop over its feet; a lunge or a fall moves it
                  ///< out of them long before the root drops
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
      {"push_alignment", WalkResidual::kPushAlignment},
      {"upright", WalkResidual::kUpright},
      {"posture", WalkResidual::kPosture},
      {"com_over_feet", WalkResidual::kComOverFeet},
      {"site_height", WalkResidual::kSiteHeight},
      {"site_position", WalkResidual::kSitePosition},
      {"foot_clearance", WalkResidual::kFootClearance},
      {"joint_acceleration", WalkResidual::kJointAcceleration},
      {"com_velocity", WalkResidual::kComVelocity},
      {"body_position", WalkResidual::kBodyPosition},
      {"box_velocity", WalkResidual::kBoxVelocity},
      {"box_rest_position", WalkResidual::kBoxRestPosition},
      {"capture_point", WalkResidual::kCapturePoint}};
  return names;
}

/// Dimension of a residual; kPerJoint / kPerFoot for those with one entry per actuated joint /
/// foot.
inline constexpr int kPerJoint = -1;
inline constexpr int kPerFoot = -2;
int ResidualSize(WalkResidual r);
/// Dimension of a residual on a robot with `joints` actuated joints and `feet` feet.
inline int ResidualSize(WalkResidual r, int joints, int feet) {
  const int n = ResidualSize(r);
  return n == kPerJoint ? joints : n == kPerFoot ? feet : n;
}

/// The term set that evaluates a residual (kSite: SiteResidual, with the term's site or body and
/// target).
enum class TermSet { kBody, kLegs, kBox, kSite };
TermSet TermSetOf(WalkResidual r);

/// A site residual (TermSetOf(kind) == TermSet::kSite) of site (or, for body_position, body) `id`
/// against `target` (1 or 3 values); returns its size, 0 for other residuals.
int SiteResidual(WalkResidual kind, int id, const double* target, const mjData* d, double* r);

using WalkCostTerm = CostTermConfig<WalkResidual>;

template <class V>
void Visit(V& v, WalkCostTerm& c) {
  v.Enum("residual", c.residual, WalkResidualNames());
  v.Enum("norm", c.norm, NormNames());
  v.Double("weight", c.weight, 0.0, 1e12);
  v.Doubles("scale", c.scale, 0, kMaxJoints, 0.0, 1e12);
  v.Double("delta", c.delta, 1e-9, 1e6);
  v.String("site", c.site);
  v.String("body", c.body);
  v.Doubles("target", c.target, 0, 3, -1e4, 1e4);
  v.Ints("phases", c.phases, 0, 10000, 0, 9999);
  const int n = ResidualSize(c.residual);
  const bool by_body = c.residual == WalkResidual::kBodyPosition;
  const bool site = TermSetOf(c.residual) == TermSet::kSite && !by_body;
  if (site && c.site.empty()) v.Fail("site", "is required by this residual (an MJCF site name)");
  if (!site && !c.site.empty()) v.Fail("site", "applies only to site_height and site_position");
  if (by_body && c.body.empty()) v.Fail("body", "is required by body_position (an MJCF body)");
  if (!by_body && !c.body.empty()) v.Fail("body", "applies only to body_position");
  const size_t targets = c.residual == WalkResidual::kSiteHeight ? 1 : site || by_body ? 3 : 0;
  if (c.target.size() != targets)
    v.Fail("target", "has " + std::to_string(c.target.size()) + " entries; allowed " +
                         std::to_string(targets) + " for this residual");
  if (!c.scale.empty() && n >= 0 && static_cast<int>(c.scale.size()) != n)
    v.Fail("scale", "has " + std::to_string(c.scale.size()) + " entries; allowed 0 or " +
                        std::to_string(n) + " for this residual");
}

}  // namespace wbmppi
