#pragma once
/// @file
/// The complete configuration of one closed-loop run, and loading it from YAML with overrides.

#include <string>
#include <vector>

#include "wbmppi/bridge/bridge_config.h"
#include "wbmppi/config/fields.h"
#include "wbmppi/estimation/state_estimator.h"
#include "wbmppi/eval/run_settings.h"
#include "wbmppi/identify/identify_config.h"
#include "wbmppi/planner/compensation_config.h"
#include "wbmppi/planner/mppi_config.h"
#include "wbmppi/plant/plant_config.h"
#include "wbmppi/render/video_config.h"
#include "wbmppi/robot/robot_description.h"
#include "wbmppi/task/walk_task.h"

namespace wbmppi {

/// The `planner` section: the planner's own settings (MppiConfig: all that MakePlanner reads) and
/// the loops' delay compensation, which the planner never reads.
struct PlannerSection : MppiConfig {
  CompensationConfig compensation;  ///< planner.compensation
};

template <class V>
void Visit(V& v, PlannerSection& c) {
  Visit(v, static_cast<MppiConfig&>(c));
  v.Struct("compensation", c.compensation);
}

struct RunConfig {
  ModelConfig model;
  RobotConfig robot;  ///< which bodies and geoms of the model are the robot's root and feet
  PlantConfig plant;  ///< plant physics engine: mujoco or ode (sim-to-sim transfer)
  SceneConfig scene;
  PlannerSection planner;
  WalkTaskConfig task;
  EstimatorConfig estimator;
  IdentifyConfig identify;  ///< online model identification beside the estimator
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
  v.Struct("identify", c.identify);
  v.Struct("run", c.run);
  v.Struct("bridge", c.bridge);
  v.Struct("video", c.video);
}

/// The plant's sections of `c`.
inline PlantSetup PlantSetupOf(const RunConfig& c) {
  return PlantSetup{
      c.model, c.scene, c.robot, c.plant, c.run.push, c.planner.dt, c.task.object_body()};
}

/// Loads `path`, applies overrides "key.path=value" (list entries as key[i] or key.i; the value is
/// parsed as YAML), validates every field and resolves model paths to absolute paths.
/// Throws ConfigError naming the file, the field and the allowed range.
RunConfig LoadRunConfig(const std::string& path, const std::vector<std::string>& overrides = {});

/// The resolved config as YAML text (every field, defaults included).
std::string ToYaml(RunConfig config);

}  // namespace wbmppi
