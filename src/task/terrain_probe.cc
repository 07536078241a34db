#include "wbmppi/task/terrain_probe.h"

#include <algorithm>
#include <cmath>

namespace wbmppi {

void TerrainProbe::Update(const mjModel* m, const mjData* d) {
  static const mjtByte kWorldGroup[mjNGROUP] = {1, 0, 0, 0, 0, 0};
  const double* xmat = d->xmat + 9 * m->body_rootid[thigh_[0]];
  const double heading[2] = {xmat[0], xmat[3]};  // trunk x axis, horizontal part
  const double hn = std::max(std::hypot(heading[0], heading[1]), 1e-9);
  double ground[kLegs];  // the higher of the ground under the thigh and `lookahead` ahead
  double under[kLegs];   // the ground under the thigh
  double mean = 0;
  for (int leg = 0; leg < kLegs; ++leg) {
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
    mean += ground[leg] / kLegs;
  }
  // Slope of the ground under the legs: front (FR, FL) vs rear (RR, RL) pair, over the thighs'
  // spacing along the heading. Not the look-ahead heights: those would pitch the trunk up while
  // the rear legs are still far from a step.
  const double front = 0.5 * (under[0] + under[1]), rear = 0.5 * (under[2] + under[3]);
  const double* f0 = d->xpos + 3 * thigh_[0];
  const double* r0 = d->xpos + 3 * thigh_[2];
  const double spacing =
      std::max(((f0[0] - r0[0]) * heading[0] + (f0[1] - r0[1]) * heading[1]) / hn, 1e-3);
  pitch_ = -std::atan2(front - rear, spacing);
  // Each thigh's reference height above the mean ground: the trunk at stance height over `mean`,
  // pitched with the slope when the pitch follows the terrain, level otherwise.
  const double half_rise = pitch_with_terrain_ ? 0.5 * (front - rear) : 0.0;
  for (int leg = 0; leg < kLegs; ++leg)
    depth_offsets_[leg] = mean + (leg < 2 ? half_rise : -half_rise) - ground[leg];
}

}  // namespace wbmppi
