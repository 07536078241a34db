#pragma once
/// @file
/// The plant's config sections: the model files, the plant's engine, control timing and
/// perturbations, and a push; `PlantSetup` gathers what SimulatedPlant is built from.

#include <string>
#include <vector>

#include "wbmppi/config/fields.h"
#include "wbmppi/plant/contact_pairs.h"
#include "wbmppi/plant/height_field_contact.h"
#include "wbmppi/plant/mujoco_model.h"
#include "wbmppi/plant/ode_world.h"
#include "wbmppi/plant/perturbation.h"
#include "wbmppi/plant/scene.h"
#include "wbmppi/robot/robot_description.h"

namespace wbmppi {

/// Planner and plant MJCF files: `file`, or both `planner` and `plant` (a config must give one or
/// the other; there is no default robot). Relative paths are resolved against the config file's
/// folder.
struct ModelConfig {
  /// One MJCF for both models (their physics then set by planner_solver and plant_solver); when
  /// given it replaces `planner` and `plant`.
  std::string file;
  std::string planner;  ///< the planner's MJCF (configs/walk.yaml: models/go1/flat_planner.xml)
  std::string plant;    ///< the plant's MJCF
  std::string keyframe = "home";  ///< initial state of the plant and initial plan controls
  SolverConfig planner_solver;    ///< overrides for the planner model only
  SolverConfig plant_solver;      ///< overrides for the plant model only
  /// The only contacts the planner model simulates (contact_pairs.h); empty: all of the model's.
  std::vector<ContactPairConfig> planner_contacts;
  /// How the planner model's height fields meet its spheres (height_field_contact.h): MuJoCo's
  /// contact per grid prism, or one contact with the surface per sphere. The plant keeps MuJoCo's.
  HeightFieldContact planner_hfield_contact = HeightFieldContact::kPrisms;
  /// Keyframes added to both models (for MJCF files without the poses wbmppi starts from).
  std::vector<KeyframeConfig> keyframes;
};

template <class V>
void Visit(V& v, ModelConfig& c) {
  v.String("file", c.file);
  v.String("planner", c.planner);
  v.String("plant", c.plant);
  v.String("keyframe", c.keyframe);
  v.Struct("planner_solver", c.planner_solver);
  v.Struct("plant_solver", c.plant_solver);
  v.List("planner_contacts", c.planner_contacts, 0);
  v.Enum("planner_hfield_contact", c.planner_hfield_contact, HeightFieldContactNames());
  v.List("keyframes", c.keyframes, 0);
}

enum class PlantEngine { kMujoco, kOde };

inline const EnumNames<PlantEngine>& PlantEngineNames() {
  static const EnumNames<PlantEngine> names = {{"mujoco", PlantEngine::kMujoco},
                                               {"ode", PlantEngine::kOde}};
  return names;
}

/// The physics engine of the plant (the planner always plans in MuJoCo).
/// When the plant reads the plan's controls.
enum class ControlTiming {
  kSpline,      ///< at every plant step, the plan evaluated at the plant's time
  kRolloutHold  ///< as the rollouts saw it: the plan at the start of each planner step (dt) after
                ///< the plan's start, held over that step
};

inline const EnumNames<ControlTiming>& ControlTimingNames() {
  static const EnumNames<ControlTiming> names = {{"spline", ControlTiming::kSpline},
                                                 {"rollout_hold", ControlTiming::kRolloutHold}};
  return names;
}

struct PlantConfig {
  PlantEngine engine = PlantEngine::kMujoco;
  OdeConfig ode;  ///< settings of the ODE plant
  /// rollout_hold by measurement (docs/ABLATIONS.md, "Control timing"): the plant then runs what
  /// the rollouts simulated; spline is the paper code's.
  ControlTiming control_timing = ControlTiming::kRolloutHold;
  PerturbConfig perturb;  ///< how the plant differs from its model file (nothing by default)
};

template <class V>
void Visit(V& v, PlantConfig& c) {
  v.Enum("engine", c.engine, PlantEngineNames());
  v.Struct("ode", c.ode);
  v.Enum("control_timing", c.control_timing, ControlTimingNames());
  v.Struct("perturb", c.perturb);
}

/// A horizontal push on a body of the plant: force [N] applied from start_s for duration_s.
struct PushConfig {
  bool enabled = false;
  double start_s = 2.0;
  double duration_s = 0.1;
  std::vector<double> force = {0.0, 30.0, 0.0};  ///< world frame [N]
  std::string body;                              ///< "": the robot's root body
};

template <class V>
void Visit(V& v, PushConfig& c) {
  v.Bool("enabled", c.enabled);
  v.Double("start_s", c.start_s, 0.0, 1e6);
  v.Double("duration_s", c.duration_s, 0.0, 1e6);
  v.Doubles("force", c.force, 3, 3, -1e4, 1e4);
  v.String("body", c.body);
}

/// The sections a SimulatedPlant is built from (RunConfig's model, scene, robot, plant and
/// run.push, and the planner step the rollouts hold each control for).
struct PlantSetup {
  ModelConfig model;
  SceneConfig scene;
  RobotConfig robot;
  PlantConfig plant;
  PushConfig push;
  double planner_dt = 0.01;  ///< [s]: plant.control_timing rollout_hold holds controls this long
  /// The free body the run scores and logs as its object (the task's: task.box_body, or its kind's
  /// `object`): the scene's box, a ball, a block, ...; a model without it has no object.
  std::string object = "box";
};

}  // namespace wbmppi
