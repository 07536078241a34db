#pragma once
/// @file
/// The names a model has, for error messages that say what the model does have.

#include <mujoco/mujoco.h>

#include <string>

namespace wbmppi {

/// The named objects of `type` among the first `n` (those `keep` accepts, if given), comma
/// separated; "none" if there are none.
std::string ModelNames(const mjModel* m, mjtObj type, int n,
                       bool (*keep)(const mjModel*, int) = nullptr);

}  // namespace wbmppi
