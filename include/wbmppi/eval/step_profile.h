#pragma once
/// @file
/// Where one mj_step of a planner model goes: MuJoCo's own stage timers (mjcb_time), averaged
/// over rollouts from given states (`wbmppi bench --stages`). For choosing a planner model: it
/// shows whether contacts, the constraint solver or the dynamics dominate before a fidelity knob
/// is tried.

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "wbmppi/eval/planner_benchmark.h"

namespace wbmppi {

/// Per-step means over every measured step [microseconds, and counts per step].
struct StepProfile {
  long steps = 0;
  double step_us = 0;          ///< mj_step, whole
  double position_us = 0;      ///< mj_fwdPosition: the four below and the rest of it
  double kinematics_us = 0;    ///< kinematics, centres of mass, tendons, transmission
  double inertia_us = 0;       ///< composite inertia and the mass matrix's factorisation
  double collision_us = 0;     ///< collision detection
  double make_us = 0;          ///< building the constraint rows (Jacobians)
  double velocity_us = 0;      ///< mj_fwdVelocity
  double actuation_us = 0;     ///< mj_fwdActuation
  double acceleration_us = 0;  ///< mj_fwdAcceleration
  double constraint_us = 0;    ///< the constraint solver (mj_fwdConstraint)
  double integration_us = 0;   ///< mj_step less mj_forward: the integrator and its checks
  double contacts = 0;         ///< d->ncon
  double rows = 0;             ///< d->nefc, constraint rows
  double solver_iterations = 0;
};

/// Steps `model` `horizon` times from each start (time, qpos, qvel; the ctrl of the same index
/// in `ctrls`, nu each, held), `repeats` times over all starts, on this thread, with MuJoCo's
/// timers on (they add two clock reads per stage). The timer callback is restored on return.
/// Throws ConfigError for no starts, horizon or repeats below 1, or a start or ctrl whose size is
/// not the model's.
StepProfile ProfileSteps(const mjModel* model, const std::vector<PlanningStart>& starts,
                         const std::vector<std::vector<double>>& ctrls, int horizon, int repeats);

/// One JSON object (a single line) with every field.
std::string ToJson(const StepProfile& profile);

}  // namespace wbmppi
