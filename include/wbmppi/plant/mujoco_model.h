#pragma once
/// @file
/// Loading MuJoCo models with precise errors, and the physics overrides (the owning handles are in
/// robot/mujoco_handles.h).

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include "wbmppi/config/fields.h"
#include "wbmppi/robot/model_names.h"
#include "wbmppi/robot/mujoco_handles.h"

namespace wbmppi {

/// Solver settings that override a model's own (planner fidelity trades, measured in
/// docs/PERFORMANCE.md).
enum class ConeOption { kKeep, kPyramidal, kElliptic };
enum class SolverOption { kKeep, kPgs, kCg, kNewton };
/// MuJoCo's constraint Jacobian layout (mjOption::jacobian): auto is dense below 60 dofs.
enum class JacobianOption { kKeep, kDense, kSparse, kAuto };

inline const EnumNames<ConeOption>& ConeOptionNames() {
  static const EnumNames<ConeOption> names = {{"keep", ConeOption::kKeep},
                                              {"pyramidal", ConeOption::kPyramidal},
                                              {"elliptic", ConeOption::kElliptic}};
  return names;
}

inline const EnumNames<SolverOption>& SolverOptionNames() {
  static const EnumNames<SolverOption> names = {{"keep", SolverOption::kKeep},
                                                {"pgs", SolverOption::kPgs},
                                                {"cg", SolverOption::kCg},
                                                {"newton", SolverOption::kNewton}};
  return names;
}

inline const EnumNames<JacobianOption>& JacobianOptionNames() {
  static const EnumNames<JacobianOption> names = {{"keep", JacobianOption::kKeep},
                                                  {"dense", JacobianOption::kDense},
                                                  {"sparse", JacobianOption::kSparse},
                                                  {"auto", JacobianOption::kAuto}};
  return names;
}

/// Physics option overrides applied to a compiled model (`model.planner_solver`,
/// `model.plant_solver`), so that one MJCF can serve as both the planner and the plant model. Every
/// default keeps the model's own value.
struct SolverConfig {
  double timestep = 0;  ///< [s]; 0 keeps the model's
  ConeOption cone = ConeOption::kKeep;
  double impratio = 0;  ///< frictional-to-normal impedance ratio; 0 keeps the model's
  SolverOption solver = SolverOption::kKeep;
  int iterations = 0;    ///< constraint solver iterations; 0 keeps the model's
  double tolerance = 0;  ///< solver tolerance; 0 keeps the model's
  /// false removes joint and tendon dry friction (zeroes dof_frictionloss and
  /// tendon_frictionloss), except on a planar scene box's joints (body "box", scene.h), where it
  /// stands for the box's floor contact
  bool frictionloss = true;
  /// false starts each step's constraint solve from the unconstrained accelerations instead of
  /// also trying the last step's solution: mjDSBL_WARMSTART, which saves MuJoCo one evaluation
  bool warmstart = true;
  /// Constraint Jacobian and Hessian layout; sparse pays where contacts touch few of the dofs
  /// (several free bodies: the box scenes), dense where they touch most (docs/PERFORMANCE.md)
  JacobianOption jacobian = JacobianOption::kKeep;
};

template <class V>
void Visit(V& v, SolverConfig& c) {
  v.Double("timestep", c.timestep, 0.0, 0.1);
  v.Enum("cone", c.cone, ConeOptionNames());
  v.Double("impratio", c.impratio, 0.0, 1000.0);
  v.Enum("solver", c.solver, SolverOptionNames());
  v.Int("iterations", c.iterations, 0, 1000);
  v.Double("tolerance", c.tolerance, 0.0, 1.0);
  v.Bool("frictionloss", c.frictionloss);
  v.Bool("warmstart", c.warmstart);
  v.Enum("jacobian", c.jacobian, JacobianOptionNames());
  if (c.impratio > 0 && c.impratio < 1) v.Fail("impratio", "0 (keep) or in [1, 1000]");
}

/// Makes MuJoCo's process-wide warning handler (mju_user_warning) silent, once per process; the
/// program calls it at start. Divergence in planner rollouts is read from mjData::warning counters
/// (printing from inside rollouts would cost time and write MUJOCO_LOG.TXT), and the plant reports
/// its own warnings from the same counters (SimulatedPlant::warnings()). Thread-safe.
void QuietMujocoWarnings();

/// Applies the overrides to a compiled model.
void ApplySolver(mjModel* m, const SolverConfig& solver);

/// A keyframe added to a model from the config (`model.keyframes`), for MJCF files that have none
/// and cannot be edited (e.g. a model a Debian package installs).
struct KeyframeConfig {
  std::string name;
  std::vector<double> qpos;  ///< the model's nq values (root position, quaternion, joints)
  std::vector<double> ctrl;  ///< empty: zeros; else the model's nu values
};

template <class V>
void Visit(V& v, KeyframeConfig& c) {
  v.String("name", c.name);
  v.Doubles("qpos", c.qpos, 1, 10000, -1e6, 1e6);
  v.Doubles("ctrl", c.ctrl, 0, 10000, -1e6, 1e6);
  if (c.name.empty()) v.Fail("name", "is required (the keyframe's name, e.g. for model.keyframe)");
}

/// MJCF elements for the keyframes ("" for none), to compile with a model (LoadModel).
std::string KeyframeXml(const std::vector<KeyframeConfig>& keyframes);

/// Loads an MJCF file. With `extra_xml` (MJCF elements) the model is compiled from a virtual file
/// beside `path` that includes it and adds those elements, so the file's own includes resolve.
/// Throws ConfigError "<what> model '<path>': <MuJoCo's message>" on failure.
ModelPtr LoadModel(const std::string& path, const std::string& what,
                   const std::string& extra_xml = "");

/// Index of keyframe `name`; throws ConfigError naming the model if there is none.
int KeyframeId(const mjModel* m, const std::string& name, const std::string& what);

}  // namespace wbmppi
