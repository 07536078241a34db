#include "wbmppi/safety/tilt_check.h"

#include <algorithm>
#include <cmath>

namespace wbmppi {

void RollPitch(const double q[4], double* roll, double* pitch) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  *roll = std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  *pitch = std::asin(std::clamp(2 * (w * y - z * x), -1.0, 1.0));
}

bool Tilted(const double quat[4], double max_rad) {
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(quat[i])) return true;
  double roll = 0, pitch = 0;
  RollPitch(quat, &roll, &pitch);
  return std::abs(roll) >= max_rad || std::abs(pitch) >= max_rad;
}

}  // namespace wbmppi
