#pragma once
/// @file
/// Owning handles for MuJoCo models and data, and loading with precise errors.

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

#include "wbmppi/config/fields.h"

namespace wbmppi {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

/// Solver settings that override a model's own (planner fidelity trades, measured in
/// docs/PERFORMANCE.md).
struct SolverConfig {
  int iterations = 0;        ///< constraint solver iterations; 0 keeps the model's
  double tolerance = 0;      ///< solver tolerance; 0 keeps the model's
  bool frictionloss = true;  ///< false disables joint dry friction (mjDSBL_FRICTIONLOSS)
};

template <class V>
void Visit(V& v, SolverConfig& c) {
  v.Int("iterations", c.iterations, 0, 1000);
  v.Double("tolerance", c.tolerance, 0.0, 1.0);
  v.Bool("frictionloss", c.frictionloss);
}

/// Makes MuJoCo's process-wide warning handler (mju_user_warning) silent, once per process; the
/// program calls it at start. Divergence in planner rollouts is read from mjData::warning counters
/// (printing from inside rollouts would cost time and write MUJOCO_LOG.TXT), and the plant reports
/// its own warnings from the same counters (MujocoPlant::warnings()). Thread-safe.
void QuietMujocoWarnings();

/// Applies the overrides to a compiled model.
void ApplySolver(mjModel* m, const SolverConfig& solver);

/// Loads an MJCF file. Throws ConfigError "<what> model '<path>': <MuJoCo's message>" on failure.
ModelPtr LoadModel(const std::string& path, const std::string& what);

/// Index of keyframe `name`; throws ConfigError naming the model if there is none.
int KeyframeId(const mjModel* m, const std::string& name, const std::string& what);

/// Throws ConfigError unless planner and plant models have the same joints, DoFs and actuators.
void CheckCompatible(const mjModel* planner, const mjModel* plant);

}  // namespace wbmppi
