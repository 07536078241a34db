#pragma once
/// @file
/// Where the planner's rollouts took the robot: the root's position in every sample of the last
/// iteration, for visualisation (a plan path and the sampled paths in RViz).

namespace wbmppi {

/// A view of the last iteration's root paths. Path n is `points` positions [m, world frame]
/// (x y z each): the start state's, then one every `stride` rollout steps. A rollout that
/// diverged repeats its last good position to the end.
struct RootPaths {
  int samples = 0;              ///< 0: not recorded
  int points = 0;               ///< per path
  int stride = 0;               ///< rollout steps between points
  double dt = 0;                ///< rollout step [s] (points are stride * dt apart)
  int best = -1;                ///< the lowest-cost sample that did not diverge (-1: none)
  const double* xyz = nullptr;  ///< samples x points x 3
  const double* path(int n) const { return xyz + static_cast<long>(n) * points * 3; }
};

}  // namespace wbmppi
