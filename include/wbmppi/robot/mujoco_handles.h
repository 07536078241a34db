#pragma once
/// @file
/// Owning handles for MuJoCo models and data (in the lowest module that links MuJoCo, so every
/// module above can own a model or data without depending on the plant).

#include <mujoco/mujoco.h>

#include <memory>

namespace wbmppi {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

}  // namespace wbmppi
