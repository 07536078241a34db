#pragma once
/// @file
/// Settings of rendered videos (`wbmppi run --video`, `wbmppi render`).

#include "wbmppi/config/fields.h"

namespace wbmppi {

struct VideoConfig {
  int width = 640;         ///< [px]
  int height = 480;        ///< [px]
  double fps = 30;         ///< frames per second of plant time
  double distance = 1.6;   ///< tracking camera distance to the root [m]
  double azimuth = 110;    ///< [deg] (90: looking along +y, from the right of a robot facing +x)
  double elevation = -20;  ///< [deg]
  bool draw_goals = true;  ///< current goal (green) and the other waypoints (grey) as markers
  int crf = 23;            ///< x264 quality (lower = better)
  /// Real-time runs: queue the logged rows and render them after the run, so rendering takes no
  /// CPU from the planner (same frames either way). false: render concurrently at nice 19.
  bool defer_in_realtime = true;
};

template <class V>
void Visit(V& v, VideoConfig& c) {
  v.Int("width", c.width, 16, 4096);
  v.Int("height", c.height, 16, 4096);
  v.Double("fps", c.fps, 1.0, 240.0);
  v.Double("distance", c.distance, 0.2, 50.0);
  v.Double("azimuth", c.azimuth, -360.0, 360.0);
  v.Double("elevation", c.elevation, -90.0, 90.0);
  v.Bool("draw_goals", c.draw_goals);
  v.Int("crf", c.crf, 0, 51);
  v.Bool("defer_in_realtime", c.defer_in_realtime);
}

}  // namespace wbmppi
