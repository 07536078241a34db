#pragma once
/// @file
/// Joint-target reference gaits: an online Raibert-heuristic trot for legged robots with any
/// number of legs, and a standing pose.

#include <array>
#include <string>
#include <vector>

#include "wbmppi/config/fields.h"
#include "wbmppi/robot/robot_description.h"

namespace wbmppi {

/// A trot leg has a hip abduction, a hip flexion (thigh) and a knee (calf) joint.
inline constexpr int kJointsPerLeg = 3;
/// One reference angle per actuator (actuator order) [rad]; entries past the robot's actuator
/// count are 0. Fixed size, so references are copied without allocation.
using JointTargets = std::array<double, kMaxJoints>;

struct GaitConfig {
  double cycle_s = 0.5;        ///< trot cycle period [s] (paper code: 0.5 / 0.74 / 1.0)
  double duty = 0.7;           ///< stance fraction of a cycle
  double swing_height = 0.10;  ///< swing apex above the stance foot height [m]
  /// Foot-centre depth below the thigh joint in stance [m]; 0 = the home pose's (LegFk of home).
  double stance_height = 0;
  /// Upper and lower leg lengths [m]; 0 = from the model: the knee body's offset from the thigh
  /// body, and the foot geom's offset from the knee body.
  double thigh_length = 0;
  double calf_length = 0;
  /// Standing (hip, thigh, calf) angles of every trot leg [rad], for a knee that bends backwards
  /// (a leg whose knee bends forwards gets the thigh and calf angles negated); empty = every
  /// joint's angle in the model's keyframe (model.keyframe).
  std::vector<double> home;
  /// Phase offset of each leg in a cycle, in leg order; empty = legs in left/right pairs, front
  /// to back, alternating: 0, 0.5 for the first pair, 0.5, 0 for the second, and so on (a trot
  /// for four legs, a tripod gait for six, alternate stepping for two).
  std::vector<double> phase_offsets;
  /// Adapt each leg's stance depth to the ground under it (rays onto geom group 0 of the planner
  /// model): a leg over higher ground gets a shorter reference, one over lower ground a longer one,
  /// so the root keeps `stance_height` above the mean ground under its feet. For steps, boxes and
  /// rough ground.
  bool terrain_aware = false;
  double terrain_lookahead = 0.15;  ///< ground is also probed this far ahead of each thigh [m]
  /// Foot references along gravity instead of along the root's z axis: the (x ahead, z down)
  /// foot positions are rotated into the root frame by the root's measured pitch, so a pitched
  /// root (stairs, a box) still stands on legs under its hips and lifts its swing feet straight
  /// up. Off (the paper's reference) the legs tilt with the root.
  bool level_feet = false;
  /// Raibert's velocity feedback: the legs step for v_cmd + speed_feedback * (v - v_cmd), v the
  /// root's measured forward speed at the iteration's start [m/s]. 0 (the paper's reference):
  /// the commanded speed alone. 1: the measured speed, so a root moving faster than commanded
  /// lands its feet further ahead.
  double speed_feedback = 0;
  /// Lateral foot placement: the legs step sideways for lateral_feedback * the root's measured
  /// lateral speed v_y at the iteration's start [m/s], as they step forwards for the forward
  /// speed: touchdown v_y T_stance / 2 to that side of the foot's standing place, back through it
  /// in stance. A leg turns its foot sideways with its hip's roll hinge (the hinge about the
  /// root's x axis above the knee), its ankle's roll hinge (about x on the foot's body) keeping
  /// the sole level; a leg without a roll hinge does not. 0 (the paper's reference): feet at their
  /// standing width.
  double lateral_feedback = 0;
  /// Turning steps: the legs turn the root toward its heading reference at the yaw rate
  /// turn_gain * (heading error) [1/s], at most max_turn_rate [rad/s], as they step forwards for
  /// the forward speed: each foot's yaw relative to the root runs from +w T_stance / 2 to
  /// -w T_stance / 2 in stance and back in swing, through the leg's hip rotation hinge (the hinge
  /// nearest the root's z axis above the knee). A leg without one does not turn. 0 (the paper's
  /// reference): the hips hold their standing rotation, and turning is the planner's alone.
  double turn_gain = 0;
  double max_turn_rate = 0.5;
};

template <class V>
void Visit(V& v, GaitConfig& c) {
  v.Double("cycle_s", c.cycle_s, 0.1, 5.0);
  v.Double("duty", c.duty, 0.5, 0.95);
  v.Double("swing_height", c.swing_height, 0.0, 0.3);
  v.Double("stance_height", c.stance_height, 0.0, 2.0);
  v.Double("thigh_length", c.thigh_length, 0.0, 2.0);
  v.Double("calf_length", c.calf_length, 0.0, 2.0);
  v.Doubles("home", c.home, 0, 3, -5.0, 5.0);
  if (!c.home.empty() && c.home.size() != 3)
    v.Fail("home",
           "has " + std::to_string(c.home.size()) + " angles; allowed 0 (from the model) or 3");
  v.Doubles("phase_offsets", c.phase_offsets, 0, kMaxFeet, 0.0, 1.0);
  v.Bool("terrain_aware", c.terrain_aware);
  v.Double("terrain_lookahead", c.terrain_lookahead, 0.0, 1.0);
  v.Bool("level_feet", c.level_feet);
  v.Double("speed_feedback", c.speed_feedback, 0.0, 2.0);
  v.Double("lateral_feedback", c.lateral_feedback, 0.0, 5.0);
  v.Double("turn_gain", c.turn_gain, 0.0, 20.0);
  v.Double("max_turn_rate", c.max_turn_rate, 0.0, 5.0);
}

/// Planar two-link leg inverse kinematics in the sagittal plane of the thigh joint.
/// @param x foot centre ahead of the thigh joint [m]; @param z foot centre below it (positive down)
/// [m]; @param knee -1: the knee bends backwards (calf angle < 0), +1: forwards (calf > 0).
/// Returns (thigh, calf) angles about the root's +y axis. Out-of-reach targets are projected onto
/// the reachable annulus.
std::array<double, 2> LegIk(double x, double z, double thigh_length, double calf_length,
                            double knee = -1);

/// Forward kinematics matching LegIk: (x ahead, z down) of the foot centre for (thigh, calf).
std::array<double, 2> LegFk(double thigh, double calf, double thigh_length, double calf_length);

/// One trot leg as the model has it (ResolveGait). A leg of three actuated joints is a hip
/// abduction, a hip flexion (thigh) and a knee (calf). A leg of any other count (a humanoid's six:
/// hip x3, knee, ankle x2) is read from the model's chain: the foot body's hinge about the root's y
/// axis is the ankle, its parent's the knee, and the parent's parent's the hip flexion; its other
/// joints hold the standing pose, and the ankle keeps the foot at its standing pitch.
struct TrotLeg {
  /// Abduction (-1 on a leg of other than three joints), thigh and calf actuators.
  std::array<int, kJointsPerLeg> actuator{};
  /// +1 if the joint's hinge axis is the root's +y axis, -1 if it is -y (thigh, calf).
  std::array<double, 2> axis_sign{1.0, 1.0};
  int ankle = -1;                ///< the ankle's pitch actuator; -1: none (a point foot)
  double ankle_axis_sign = 1.0;  ///< as axis_sign, for the ankle
  /// The hip's roll actuator (a hinge within 45 degrees of the root's x axis above the knee: a
  /// three-joint leg's abduction) and the ankle's (on the foot's body); -1: none. Each with its
  /// axis' x component in the root frame (+1: the +x axis; MuJoCo's humanoid's ankle leans 27
  /// degrees up from x, 0.894).
  int hip_roll = -1, ankle_roll = -1;
  double hip_roll_x = 1.0, ankle_roll_x = 1.0;
  /// The hip's rotation actuator, a hinge within 45 degrees of the root's z axis above the knee,
  /// and its axis' z component in the root frame; -1: none.
  int hip_yaw = -1;
  double hip_yaw_z = 1.0;
  double foot_pitch = 0;  ///< thigh + calf + ankle about the root's +y, standing [rad]
  /// Thigh joint to knee joint, knee joint to ankle joint (or to the foot geom) [m].
  double thigh_length = 0, calf_length = 0;
  /// Depth of the calf's end (the ankle joint, or the foot) below the thigh joint in stance [m].
  double stance_height = 0;
  double knee = -1;         ///< knee direction, as LegIk's
  double phase_offset = 0;  ///< in [0, 1)
};

/// The gait resolved against a model: each trot leg's geometry and the standing pose.
struct GaitModel {
  std::vector<double> home;   ///< standing angle per actuator [rad]
  std::vector<TrotLeg> legs;  ///< empty when the robot cannot trot
  std::string no_trot;        ///< why the robot cannot trot ("" when it can)
};

/// A fixed-period trot: each leg cycles with its phase offset (by default diagonal pairs half a
/// cycle apart). In stance a foot sits its stance height below its thigh joint and moves back at
/// the commanded speed, from v*T_stance/2 ahead of the hip to v*T_stance/2 behind it; in swing it
/// returns forward under a triangular height profile with apex `swing_height`. Touchdown at
/// v*T_stance/2 ahead of the hip is the Raibert heuristic. Joints outside the trot legs, and the
/// abduction joints, hold the standing pose. Computed online for any time; no tables.
class TrotGait {
 public:
  /// `timing` gives cycle, duty, swing height and level_feet; `model` the legs and pose.
  TrotGait(const GaitConfig& timing, GaitModel model);

  /// Phase in [0, 1) of leg `leg` at time t [s] since the gait started; stance is [0, duty).
  double Phase(int leg, double t) const;
  bool InStance(int leg, double t) const { return Phase(leg, t) < config_.duty; }

  /// Foot centre (x ahead, z down) relative to the thigh joint at time t for forward speed v [m/s],
  /// with `depth_offset` [m] added to the stance depth (terrain-aware references).
  std::array<double, 2> Foot(int leg, double t, double v, double depth_offset = 0) const;

  /// Swing lift of leg `leg` at time t [s] above its stance depth [m]; 0 in stance.
  double SwingLift(int leg, double t) const;

  /// Joint targets at time t for forward speed v [m/s], with optional per-leg stance depth
  /// offsets [m] (one per leg, or nullptr). With `level_feet` the feet are placed in the
  /// gravity-aligned frame of a root pitched by `pitch` [rad] (about its y axis, positive = nose
  /// down); otherwise `pitch` is ignored.
  /// `lateral` [m/s] moves each foot sideways as `v` moves it forwards (lateral_feedback), and
  /// `yaw_rate` [rad/s] turns each foot about its hip as it does (turn_gain).
  JointTargets Targets(double t, double v, const double* depth_offsets = nullptr, double pitch = 0,
                       double lateral = 0, double yaw_rate = 0) const;

  /// The standing pose.
  JointTargets Stand() const { return stand_; }

  int legs() const { return static_cast<int>(model_.legs.size()); }
  int joints() const { return static_cast<int>(model_.home.size()); }
  const TrotLeg& leg(int i) const { return model_.legs[i]; }
  const GaitModel& model() const { return model_; }
  double stance_time() const { return config_.duty * config_.cycle_s; }
  const GaitConfig& config() const { return config_; }

 private:
  GaitConfig config_;
  GaitModel model_;
  JointTargets stand_{};
};

/// The default phase offset of leg `leg` (GaitConfig::phase_offsets).
double DefaultPhaseOffset(int leg);

}  // namespace wbmppi
