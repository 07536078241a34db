#pragma once
/// @file
/// A run's settings as the monitor scores it: duration, success rule and radii, falls, a push.

#include <vector>

#include "wbmppi/config/fields.h"
#include "wbmppi/eval/success_predicates.h"
#include "wbmppi/plant/plant_config.h"

namespace wbmppi {

/// What counts as success (besides never falling).
enum class SuccessMode {
  kFinalGoal,   ///< the last phase's position reached within success_radius and still there at the
                ///< end
  kAllPhases,   ///< every phase's completion condition met, in order (waypoint loops)
  kBox,         ///< the box within box_radius of task.box_target at any time
  kPredicates,  ///< every entry of run.predicates met (success_predicates.h)
};

inline const EnumNames<SuccessMode>& SuccessModeNames() {
  static const EnumNames<SuccessMode> names = {{"final_goal", SuccessMode::kFinalGoal},
                                               {"all_phases", SuccessMode::kAllPhases},
                                               {"box", SuccessMode::kBox},
                                               {"predicates", SuccessMode::kPredicates}};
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
  /// success: predicates: what success is, every entry met (and require_height, if set).
  std::vector<SuccessPredicateConfig> predicates;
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
  v.List("predicates", c.predicates, 0);
  if (c.success == SuccessMode::kPredicates && c.predicates.empty())
    v.Fail("predicates", "is required by success: predicates (a list of predicates)");
  if (c.success != SuccessMode::kPredicates && !c.predicates.empty())
    v.Fail("predicates", "applies only with success: predicates");
}

}  // namespace wbmppi
