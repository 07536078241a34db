#pragma once
/// @file
/// Safety check: root roll or pitch past a threshold (a fall in progress).

namespace wbmppi {

/// Roll and pitch [rad] (ZYX Euler angles) of a unit quaternion (w, x, y, z).
void RollPitch(const double quat[4], double* roll, double* pitch);

/// True if |roll| or |pitch| >= max_rad (MIT's stack stops at 0.5 rad), or the quaternion is not
/// finite.
bool Tilted(const double quat[4], double max_rad);

}  // namespace wbmppi
