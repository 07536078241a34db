#pragma once
/// @file
/// Ground heights under a legged robot's legs, probed with rays: the stance depth offsets that keep
/// the root at stance height over uneven ground, and the ground's slope under the legs.

#include <mujoco/mujoco.h>

#include <array>
#include <vector>

#include "wbmppi/task/gait.h"

namespace wbmppi {

/// Probes geom group 0 of the planner model under each thigh (and `lookahead` ahead of it) once
/// per iteration. Legs come in left/right pairs from front to back (gait.h's leg order): the
/// first two legs are the front pair, the last two the rear pair, and the front half of the legs
/// rises with the slope.
class TerrainProbe {
 public:
  /// @param thigh_bodies each leg's upper-leg body (probed under its origin); 2 to kMaxFeet.
  /// @param lookahead the ground is also probed this far ahead along the heading [m].
  /// @param pitch_with_terrain the root pitches with the slope (front thighs half the front-rear
  ///        rise higher, rear ones lower); else it stays level over the mean ground.
  TerrainProbe(const std::vector<int>& thigh_bodies, double lookahead, bool pitch_with_terrain);

  /// Probes the ground for the state d (after mj_forward).
  void Update(const mjModel* m, const mjData* d);

  /// Per-leg stance depth offsets [m] of the last Update() (entries past the leg count are 0).
  const std::array<double, kMaxFeet>& depth_offsets() const { return depth_offsets_; }
  /// Ground slope [rad] under the legs, positive = nose down (about the root's y axis).
  double pitch() const { return pitch_; }

 private:
  std::array<int, kMaxFeet> thigh_{};
  int legs_ = 0;
  double lookahead_;
  bool pitch_with_terrain_;
  std::array<double, kMaxFeet> depth_offsets_{};
  double pitch_ = 0;
};

}  // namespace wbmppi
