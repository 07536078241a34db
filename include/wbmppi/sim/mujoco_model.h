#pragma once
/// @file
/// Owning handles for MuJoCo models and data, and loading with precise errors.

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

namespace wbmppi {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

/// Loads an MJCF file. Throws ConfigError "<what> model '<path>': <MuJoCo's message>" on failure.
ModelPtr LoadModel(const std::string& path, const std::string& what);

/// Index of keyframe `name`; throws ConfigError naming the model if there is none.
int KeyframeId(const mjModel* m, const std::string& name, const std::string& what);

/// Throws ConfigError unless planner and plant models have the same joints, DoFs and actuators.
void CheckCompatible(const mjModel* planner, const mjModel* plant);

}  // namespace wbmppi
