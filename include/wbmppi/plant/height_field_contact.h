#pragma once
/// @file
/// A sphere against a height field as one contact with its surface
/// (`model.planner_hfield_contact`).
///
/// MuJoCo collides a height field with any geom through its general convex path: every triangular
/// prism of the grid under the geom is a convex body, each is tested by MPR, and each one the geom
/// touches is a contact of its own. A Go1 foot (a 2.3 cm sphere) on a 2.5 cm grid so gets six or
/// seven contacts where it stands, and the planner's rough-ground iteration goes mostly to those
/// MPR calls and to the constraint rows they make (docs/PERFORMANCE.md). The surface contact
/// instead finds, in closed form, the point of the grid's triangulated surface nearest the sphere's
/// centre (each triangle's nearest point, over the cells within the sphere's reach), and returns
/// that one contact: its normal from the surface point to the centre, its distance that length
/// less the radius. On a plane the two agree (tests/height_field_contact_test.cc); on a smooth
/// terrain the one contact is the sphere's, where MuJoCo's several stand for it.
///
/// It takes effect through MuJoCo's collision table (`mjCOLLISIONFUNC`, public in mujoco.h): its
/// height-field–sphere entry is replaced, once per process, by a dispatcher that calls the surface
/// contact for a height field geom marked in its model, and MuJoCo's own function for every other.
/// The mark is the geom's first user value (`geom_user`), so copies of a marked model
/// (mj_copyModel: randomised and identified planner models) keep it, and unmarked models (the
/// plant, always) collide exactly as MuJoCo does.

#include <mujoco/mujoco.h>

#include <string>

#include "wbmppi/config/fields.h"

namespace wbmppi {

/// How the planner model's height fields collide with spheres.
enum class HeightFieldContact {
  kPrisms,   ///< MuJoCo's own: a contact per touching prism of the grid
  kSurface,  ///< one contact per sphere, with the triangulated surface
};

inline const EnumNames<HeightFieldContact>& HeightFieldContactNames() {
  static const EnumNames<HeightFieldContact> names = {{"prisms", HeightFieldContact::kPrisms},
                                                      {"surface", HeightFieldContact::kSurface}};
  return names;
}

/// MJCF that gives every geom one user value, the room MarkSurfaceContact writes its mark in
/// (pass it as a model loader's extra XML).
std::string SurfaceContactXml();

/// Marks every height field geom of `m` for the surface contact and installs the dispatcher.
/// Throws ConfigError naming `what` when `m` has no height field or its geoms do not have exactly
/// one user value, all 0 (SurfaceContactXml; an MJCF with geom user data of its own cannot be
/// marked).
void MarkSurfaceContact(mjModel* m, const std::string& what);

/// True if height field geom `g` of `m` is marked.
bool HasSurfaceContact(const mjModel* m, int g);

/// Replaces the collision table's height-field–sphere entry by the dispatcher, once per process
/// (thread-safe; every model loader calls it before a model is used).
void InstallHeightFieldContact();

/// The surface contact of height field geom `hfield` and sphere geom `sphere` at `d`'s geom poses:
/// 0 contacts (farther than `margin`, or beyond the grid's extent) or 1 in `con` (dist, pos, and
/// frame[0..2] the normal from the height field toward the sphere; frame[3..5] zero), as a MuJoCo
/// collision function fills it. No allocation.
int SphereHeightFieldSurface(const mjModel* m, const mjData* d, mjContact* con, int hfield,
                             int sphere, mjtNum margin);

}  // namespace wbmppi
