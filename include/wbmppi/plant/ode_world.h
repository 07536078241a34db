#pragma once
/// @file
/// A second, independent physics engine for the plant: the Open Dynamics Engine (Gazebo classic's
/// default), built from the compiled MuJoCo plant model, for sim-to-sim transfer (paper SS IV-F).

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

#include "wbmppi/config/fields.h"

namespace wbmppi {

struct OdeConfig {
  int substeps = 4;           ///< ODE steps per plant step (0.002 s / 4 = 0.5 ms)
  bool quickstep = false;     ///< dWorldQuickStep (iterative) instead of dWorldStep (direct)
  int iterations = 50;        ///< quickstep iterations
  double contact_erp = 0.2;   ///< contact error reduction per ODE step
  double contact_cfm = 1e-5;  ///< contact constraint force mixing (softness)
  int max_contacts = 8;       ///< contact points per geom pair
};

template <class V>
void Visit(V& v, OdeConfig& c) {
  v.Int("substeps", c.substeps, 1, 100);
  v.Bool("quickstep", c.quickstep);
  v.Int("iterations", c.iterations, 1, 1000);
  v.Double("contact_erp", c.contact_erp, 0.0, 1.0);
  v.Double("contact_cfm", c.contact_cfm, 0.0, 1.0);
  v.Int("max_contacts", c.max_contacts, 1, 64);
}

/// The same bodies (mass, COM, principal inertia), hinge joints (axes, anchors, limits, damping,
/// friction loss as a zero-velocity motor with that force limit), primitive geoms (plane, sphere,
/// capsule, cylinder, box; with MuJoCo's contype/conaffinity and parent-child filters and
/// friction = the pair's maximum) and gravity as the MuJoCo model. Actuators: the model's position
/// servos tau = kp (ctrl - q) clamped to the force range, joint damping -kd qd, both evaluated at
/// every ODE substep from the model's current gains (so SimulatedPlant::StepPd works unchanged).
/// xfrc_applied forces act at body COMs. Not modelled: joint armature, MuJoCo's soft-contact
/// parameters (ODE's ERP/CFM instead), height fields (rejected).
///
/// After each Step the ODE state is written into the mjData's qpos/qvel/time and mj_forward runs,
/// so sensors, monitors and logs read one layout whatever the engine.
class OdeWorld {
 public:
  /// Builds the world from `m` and starts it in the state of `d` (after mj_forward).
  /// Throws ConfigError for what ODE cannot represent (e.g. a height field).
  OdeWorld(const mjModel* m, const mjData* d, const OdeConfig& config);
  ~OdeWorld();
  OdeWorld(const OdeWorld&) = delete;
  OdeWorld& operator=(const OdeWorld&) = delete;

  /// Advances m->opt.timestep with d->ctrl and d->xfrc_applied; updates d (mirror, mj_forward).
  void Step(const mjModel* m, mjData* d);

  /// Number of ODE contact joints in the last substep.
  int contacts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wbmppi
