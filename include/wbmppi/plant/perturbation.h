#pragma once
/// @file
/// How the simulated robot differs from its model file: payload, masses, motor gains and limits,
/// joint damping and dry friction, floor and object friction (plant.perturb). Applied to the plant
/// model only, so the planner plans with the nominal model; the delays of the same config are the
/// plant's business (SimulatedPlant), not the model's.

#include <vector>

#include "wbmppi/config/fields.h"
#include "wbmppi/planner/mppi_config.h"
#include "wbmppi/plant/mujoco_model.h"

namespace wbmppi {

/// Every field's default leaves the model as loaded.
struct PerturbConfig {
  double payload_kg = 0;  ///< a point mass added to the root body [kg], 0 .. 50
  /// The payload's position in the root body's frame [m], each component in [-0.5, 0.5].
  std::vector<double> payload_offset = {0.0, 0.0, 0.0};
  double mass_scale = 1;          ///< every body's mass and inertia (before the payload), 0.2 .. 5
  double kp_scale = 1;            ///< every actuator's gain (gainprm[0], and biasprm[1] of servos)
  double force_limit_scale = 1;   ///< every force-limited actuator's force range, 0.1 .. 5
  double damping_scale = 1;       ///< every dof's damping, 0 .. 10
  double frictionloss_scale = 1;  ///< every dof's dry friction (frictionloss), 0 .. 10
  /// Sliding friction of every contact with the ground (geoms "floor", "terrain", "stepI", and
  /// the box-floor pair of a free box), exactly: the ground geoms get a higher contact priority,
  /// so MuJoCo's larger-of-the-two rule does not apply (they then also impose their condim).
  /// Negative: unchanged. At most 5.
  double floor_friction = -1;
  /// Sliding friction of every contact with the scene's box (body "box"), exactly, the same way.
  /// Negative: unchanged. At most 5.
  double object_friction = -1;
  /// Commands reach the actuators this late [s] (a ring buffer of plant steps), 0 .. 0.5; a
  /// multiple of the plant timestep.
  double actuation_delay_s = 0;
  /// The controller (planner or estimator) sees the plant's state this late [s], 0 .. 0.5; a
  /// multiple of the plant timestep.
  double state_delay_s = 0;
};

template <class V>
void Visit(V& v, PerturbConfig& c) {
  v.Double("payload_kg", c.payload_kg, 0.0, 50.0);
  v.Doubles("payload_offset", c.payload_offset, 3, 3, -0.5, 0.5);
  v.Double("mass_scale", c.mass_scale, 0.2, 5.0);
  v.Double("kp_scale", c.kp_scale, 0.1, 5.0);
  v.Double("force_limit_scale", c.force_limit_scale, 0.1, 5.0);
  v.Double("damping_scale", c.damping_scale, 0.0, 10.0);
  v.Double("frictionloss_scale", c.frictionloss_scale, 0.0, 10.0);
  v.Double("floor_friction", c.floor_friction, -1.0, 5.0);
  v.Double("object_friction", c.object_friction, -1.0, 5.0);
  v.Double("actuation_delay_s", c.actuation_delay_s, 0.0, 0.5);
  v.Double("state_delay_s", c.state_delay_s, 0.0, 0.5);
}

/// True for the ground geoms plant.perturb.floor_friction changes: "floor", "terrain", "stepI".
bool IsGroundGeom(const mjModel* m, int geom);

/// Adds a point mass `mass` [kg] at `offset` (body frame) [m] to body `body`: its mass, centre of
/// mass and inertia about the new centre (re-diagonalised). Derived constants are not updated
/// (mj_setConst). Allocation-free.
void AddPointMass(mjModel* m, int body, double mass, const double offset[3]);

/// True if the config changes the model (any field but the two delays).
bool ChangesModel(const PerturbConfig& p);

/// Applies the model part of `p` to a compiled model whose root body is `root_body`, then
/// recomputes its derived constants. `what` names the model in errors ("plant"). Throws
/// ConfigError naming the field when the model cannot take it (a friction for a scene without
/// ground geoms or without a box).
void ApplyPerturbation(mjModel* m, int root_body, const PerturbConfig& p, const char* what);

/// The M perturbations of planner.robust, drawn uniformly from its ranges with its seed (the same
/// seed gives the same draws on every machine); the first is no perturbation when
/// include_nominal. Payloads sit at the root body's origin.
std::vector<PerturbConfig> DrawPerturbations(const RobustConfig& robust);

/// Copies of `model` perturbed by DrawPerturbations(robust) (root body `root_body`).
std::vector<ModelPtr> MakeRobustModels(const mjModel* model, int root_body,
                                       const RobustConfig& robust);

/// A delay of `delay_s` in steps of `dt`; throws ConfigError naming `field` unless it is a
/// whole number of steps (within 1e-9 s).
int DelaySteps(double delay_s, double dt, const char* field);

}  // namespace wbmppi
