#pragma once
/// @file
/// An exact test before MuJoCo's narrow phase for every geom pair with a box.
///
/// MuJoCo skips a geom pair's narrow phase only when the two bounding spheres are apart. A long box
/// has a large one: the stairs' steps run to the landing (radius about 1 m), so every robot geom
/// stays within it and pays the box's narrow phase at every rollout step (box-box separating axes,
/// capsule-box closest points, cylinder-box MPR) although it is tens of centimetres from the box.
/// The filter instead measures the distance from the other geom's bounding sphere to the box
/// itself (its centre against the box, clamped in the box's frame, less its radius). Where that
/// exceeds the margin no point of the geom is within the margin of the box, so MuJoCo's function
/// would return no contact either, and the filter returns none without calling it; otherwise it
/// calls MuJoCo's function. Every result is MuJoCo's: the plant's and the planner's contacts, and
/// so every log, are unchanged (tests/box_collision_filter_test.cc, scripts/compare_logs.sh).
///
/// It takes effect through MuJoCo's collision table (`mjCOLLISIONFUNC`): its entries for a box with
/// a sphere, capsule, ellipsoid, cylinder, box or mesh are replaced, once per process, by the
/// filtered ones.

#include <mujoco/mujoco.h>

namespace wbmppi {

/// Installs the filter in the collision table, once per process (thread-safe; every model loader
/// calls it before a model is used).
void InstallBoxCollisionFilter();

/// True once InstallBoxCollisionFilter has run in this process.
bool BoxCollisionFilterInstalled();

/// True if geom `other`'s bounding sphere is farther than `margin` from box geom `box` at `d`'s
/// poses (so that no contact between them is possible).
bool ApartFromBox(const mjModel* m, const mjData* d, int box, int other, mjtNum margin);

}  // namespace wbmppi
