#include "wbmppi/plant/box_collision_filter.h"

#include <atomic>
#include <cmath>
#include <mutex>

namespace wbmppi {
namespace {

mjfCollision mujoco_function[mjNGEOMTYPES][mjNGEOMTYPES] = {};  // the table's entries before
std::atomic<bool> installed{false};

// The table is indexed by the lower geom type first, so g1 is of type T1 and g2 of type T2.
template <int T1, int T2>
int Filtered(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin) {
  if (T1 == mjGEOM_BOX && ApartFromBox(m, d, g1, g2, margin)) return 0;
  if (T2 == mjGEOM_BOX && ApartFromBox(m, d, g2, g1, margin)) return 0;
  return mujoco_function[T1][T2](m, d, con, g1, g2, margin);
}

template <int T1, int T2>
void Replace() {
  mujoco_function[T1][T2] = mjCOLLISIONFUNC[T1][T2];
  if (mujoco_function[T1][T2]) mjCOLLISIONFUNC[T1][T2] = Filtered<T1, T2>;
}

}  // namespace

bool ApartFromBox(const mjModel* m, const mjData* d, int box, int other, mjtNum margin) {
  const mjtNum* c = d->geom_xpos + 3 * box;
  const mjtNum* R = d->geom_xmat + 9 * box;
  const mjtNum* half = m->geom_size + 3 * box;
  const mjtNum* p = d->geom_xpos + 3 * other;
  const mjtNum rel[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
  double outside2 = 0;
  for (int k = 0; k < 3; ++k) {
    // The centre's coordinate along the box's axis k (column k of its rotation), beyond the face.
    const double local = R[k] * rel[0] + R[3 + k] * rel[1] + R[6 + k] * rel[2];
    const double beyond = std::fabs(local) - half[k];
    if (beyond > 0) outside2 += beyond * beyond;
  }
  const double reach = m->geom_rbound[other] + margin;
  return outside2 > reach * reach;
}

void InstallBoxCollisionFilter() {
  static std::once_flag once;
  std::call_once(once, [] {
    Replace<mjGEOM_SPHERE, mjGEOM_BOX>();
    Replace<mjGEOM_CAPSULE, mjGEOM_BOX>();
    Replace<mjGEOM_ELLIPSOID, mjGEOM_BOX>();
    Replace<mjGEOM_CYLINDER, mjGEOM_BOX>();
    Replace<mjGEOM_BOX, mjGEOM_BOX>();
    Replace<mjGEOM_BOX, mjGEOM_MESH>();
    installed = true;
  });
}

bool BoxCollisionFilterInstalled() { return installed; }

}  // namespace wbmppi
