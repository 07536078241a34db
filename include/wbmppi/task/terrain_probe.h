#pragma once
/// @file
/// Ground heights under a quadruped's legs, probed with rays: the stance depth offsets that keep
/// the trunk at stance height over uneven ground, and the ground's slope under the legs.

#include <mujoco/mujoco.h>

#include <array>

#include "wbmppi/task/gait.h"

namespace wbmppi {

/// Probes geom group 0 of the planner model under each thigh (and `lookahead` ahead of it) once
/// per iteration. Legs 0, 1 are the front pair and 2, 3 the rear pair (gait.h's leg order).
class TerrainProbe {
 public:
  /// @param thigh_bodies each leg's upper-leg body (probed under its origin).
  /// @param lookahead the ground is also probed this far ahead along the heading [m].
  /// @param pitch_with_terrain the trunk pitches with the slope (front thighs half the front-rear
  ///        rise higher, rear ones lower); else it stays level over the mean ground.
  TerrainProbe(const std::array<int, kLegs>& thigh_bodies, double lookahead,
               bool pitch_with_terrain)
      : thigh_(thigh_bodies), lookahead_(lookahead), pitch_with_terrain_(pitch_with_terrain) {}

  /// Probes the ground for the state d (after mj_forward).
  void Update(const mjModel* m, const mjData* d);

  /// Per-leg stance depth offsets [m] of the last Update().
  const std::array<double, kLegs>& depth_offsets() const { return depth_offsets_; }
  /// Ground slope [rad] under the legs, positive = nose down (about the trunk's y axis).
  double pitch() const { return pitch_; }

 private:
  std::array<int, kLegs> thigh_;
  double lookahead_;
  bool pitch_with_terrain_;
  std::array<double, kLegs> depth_offsets_{};
  double pitch_ = 0;
};

}  // namespace wbmppi
