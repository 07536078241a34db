#pragma once
/// @file
/// The complete configuration of one closed-loop run, and loading it from YAML with overrides.

#include <string>
#include <vector>

#include "wbmppi/bridge/bridge_config.h"
#include "wbmppi/config/fields.h"
#include "wbmppi/estimation/state_estimator.h"
#include "wbmppi/planner/mppi_config.h"
#include "wbmppi/plant/contact_pairs.h"
#include "wbmppi/plant/ode_world.h"
#include "wbmppi/plant/perturbation.h"
#include "wbmppi/plant/scene.h"
#include "wbmppi/render/video_config.h"
#include "wbmppi/robot/robot_description.h"
#include "wbmppi/task/walk_task.h"

namespace wbmppi {

/// Planner and plant MJCF files. Relative paths are resolved against the config file's folder.
struct ModelConfig {
  /// One MJCF for both models (their physics then set by planner_solver and plant_solver); when
  /// given it replaces `planner` and `plant`.
  std::string file;
  std::string planner = "../models/go1/flat_planner.xml";
  std::string plant = "../models/go1/flat_plant.xml";
  std::string keyframe = "home";  ///< initial state of the plant and initial plan controls
  SolverConfig planner_solver;    ///< overrides for the planner model only
  SolverConfig plant_solver;      ///< overrides for the plant model only
  /// The only contacts the planner model simulates (contact_pairs.h); empty: all of the model's.
  std::vector<ContactPairConfig> planner_contacts;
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

/// What counts as success (besides never falling).
enum class SuccessMode {
  kFinalGoal,  ///< the last phase's position reached within success_radius and still there at the
               ///< end
  kAllPhases,  ///< every phase's completion condition met, in order (waypoint loops)
  kBox,        ///< the box within box_radius of task.box_target at any time
};

inline const EnumNames<SuccessMode>& SuccessModeNames() {
  static const EnumNames<SuccessMode> names = {{"final_goal", SuccessMode::kFinalGoal},
                                               {"all_phases", SuccessMode::kAllPhases},
                                               {"box", SuccessMode::kBox}};
  return names;
}

/// Closed-loop settings and success/failure checks.
struct RunSettings {
  bool realtime =
      false;  ///< real-time mode (planner thread + wall-clock plant) instead of synchronous
  double duration_s = 6.0;  ///< simulated time [s]
  double success_radius =
      0.1;                    ///< final goal counts as reached within this horizontal distance [m]
  double fall_height = 0.15;  ///< fallen if the root is lower [m]
  double min_upright = 0.5;   ///< fallen if the root z axis' world z component is lower (cos 60°)
  bool stop_on_fall = true;
  SuccessMode success = SuccessMode::kFinalGoal;
  bool stop_on_success = false;  ///< end the run once a box or all-phases success is achieved
  double box_radius = 0.3;       ///< box success radius [m] (paper: 0.3)
  double require_height = 0;  ///< if > 0, success also needs the root to have reached this height
                              ///< [m]
  PushConfig push;
};

template <class V>
void Visit(V& v, RunSettings& c) {
  v.Bool("realtime", c.realtime);
  v.Double("duration_s", c.duration_s, 0.0, 1e6);
  v.Double("success_radius", c.success_radius, 1e-4, 100.0);
  v.Double("fall_height", c.fall_height, -1e3, 10.0);
  v.Double("min_upright", c.min_upright, -1.0, 1.0);
  v.Bool("stop_on_fall", c.stop_on_fall);
  v.Enum("success", c.success, SuccessModeNames());
  v.Bool("stop_on_success", c.stop_on_success);
  v.Double("box_radius", c.box_radius, 1e-3, 100.0);
  v.Double("require_height", c.require_height, 0.0, 100.0);
  v.Struct("push", c.push);
}

struct RunConfig {
  ModelConfig model;
  RobotConfig robot;  ///< which bodies and geoms of the model are the robot's root and feet
  PlantConfig plant;  ///< plant physics engine: mujoco or ode (sim-to-sim transfer)
  SceneConfig scene;
  MppiConfig planner;
  WalkTaskConfig task;
  EstimatorConfig estimator;
  RunSettings run;
  BridgeConfig bridge;  ///< robot bridge and safety layer (`wbmppi control` / `sim-robot`)
  VideoConfig video;    ///< `wbmppi run --video` and `wbmppi render`
};

template <class V>
void Visit(V& v, RunConfig& c) {
  v.Struct("model", c.model);
  v.Struct("robot", c.robot);
  v.Struct("plant", c.plant);
  v.Struct("scene", c.scene);
  v.Struct("planner", c.planner);
  v.Struct("task", c.task);
  v.Struct("estimator", c.estimator);
  v.Struct("run", c.run);
  v.Struct("bridge", c.bridge);
  v.Struct("video", c.video);
}

/// Loads `path`, applies overrides "key.path=value" (list entries as key[i] or key.i; the value is
/// parsed as YAML), validates every field and resolves model paths to absolute paths.
/// Throws ConfigError naming the file, the field and the allowed range.
RunConfig LoadRunConfig(const std::string& path, const std::vector<std::string>& overrides = {});

/// The resolved config as YAML text (every field, defaults included).
std::string ToYaml(RunConfig config);

}  // namespace wbmppi
