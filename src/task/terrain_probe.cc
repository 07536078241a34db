#include "wbmppi/task/terrain_probe.h"

#include <algorithm>
#include <cmath>

#include "wbmppi/config/config_error.h"

namespace wbmppi {

TerrainProbe::TerrainProbe(const std::vector<int>& thigh_bodies, double lookahead,
                           bool pitch_with_terrain)
    : legs_(static_cast<int>(thigh_bodies.size())),
      lookahead_(lookahead),
      pitch_with_terrain_(pitch_with_terrain) {
  if (legs_ < 2 || legs_ > kMaxFeet)
    throw ConfigError("task.gait.terrain_aware: needs 2 to " + std::to_string(kMaxFeet) +
                      " legs; the robot has " + std::to_string(legs_));
  std::copy(thigh_bodies.begin(), thigh_bodies.end(), thigh_.begin());
}

void TerrainProbe::Update(const mjModel* m, const mjData* d) {
  static const mjtByte kWorldGroup[mjNGROUP] = {1, 0, 0, 0, 0, 0};
  const double* xmat = d->xmat + 9 * m->body_rootid[thigh_[0]];
  const double heading[2] = {xmat[0], xmat[3]};  // root x axis, horizontal part
  const double hn = std::max(std::hypot(heading[0], heading[1]), 1e-9);
  double ground[kMaxFeet];  // the higher of the ground under the thigh and `lookahead` ahead
  double under[kMaxFeet];   // the ground under the thigh
  double mean = 0;
  const int n = legs_, rear = n - 2;
  for (int leg = 0; leg < n; ++leg) {
    const double* hip = d->xpos + 3 * thigh_[leg];
    ground[leg] = -1e9;
    for (double ahead : {0.0, lookahead_}) {
      const double from[3] = {hip[0] + ahead * heading[0] / hn, hip[1] + ahead * heading[1] / hn,
                              hip[2] + 0.5};
      const double down[3] = {0, 0, -1};
      int geom = -1;
      const double dist = mj_ray(m, d, from, down, kWorldGroup, 1, -1, &geom);
      const double z = dist >= 0 ? from[2] - dist : 0.0;
      if (ahead == 0.0) under[leg] = z;
      ground[leg] = std::max(ground[leg], z);
    }
    mean += ground[leg] / n;
  }
  // Slope of the ground under the legs: front vs rear pair, over the thighs' spacing along the
  // heading. Not the look-ahead heights: those would pitch the root up while the rear legs are
  // still far from a step.
  const double front = 0.5 * (under[0] + under[1]);
  const double back = 0.5 * (under[rear] + under[rear + 1]);
  const double* f0 = d->xpos + 3 * thigh_[0];
  const double* r0 = d->xpos + 3 * thigh_[rear];
  const double spacing =
      std::max(((f0[0] - r0[0]) * heading[0] + (f0[1] - r0[1]) * heading[1]) / hn, 1e-3);
  pitch_ = -std::atan2(front - back, spacing);
  // Each thigh's reference height above the mean ground: the root at stance height over `mean`,
  // pitched with the slope when the pitch follows the terrain, level otherwise.
  const double half_rise = pitch_with_terrain_ ? 0.5 * (front - back) : 0.0;
  for (int leg = 0; leg < n; ++leg)
    depth_offsets_[leg] = mean + (2 * leg < n ? half_rise : -half_rise) - ground[leg];
}

}  // namespace wbmppi
