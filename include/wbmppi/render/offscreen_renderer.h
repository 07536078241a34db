#pragma once
/// @file
/// MuJoCo's renderer on an offscreen OSMesa (software) OpenGL context: no display needed.

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "wbmppi/render/video_config.h"

namespace wbmppi {

/// Extra things drawn into a frame, in world coordinates [m].
struct Markers {
  std::array<double, 3> goal{};
  bool has_goal = false;
  std::vector<std::array<double, 3>> waypoints;
};

/// One OpenGL context per renderer, bound to the thread that constructs it: construct and use it
/// on one thread. Frames are RGB, width x height, rows top to bottom.
class OffscreenRenderer {
 public:
  /// @param model enlarges its offscreen buffer size (vis.global.offwidth/offheight) to the frame.
  /// @param track_body body the camera follows (-1: a free camera, see SetFixedCamera).
  /// Throws IoError if no OpenGL context can be made.
  OffscreenRenderer(mjModel* model, const VideoConfig& config, int track_body);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Renders the state `d` (kinematics computed) into rgb (resized to width * height * 3).
  void Render(const mjData* d, const Markers& markers, std::vector<std::uint8_t>* rgb);

  /// A free camera instead of tracking: looking at `lookat` from distance/azimuth/elevation.
  void SetFixedCamera(const std::array<double, 3>& lookat);

  int width() const { return config_.width; }
  int height() const { return config_.height; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  VideoConfig config_;
};

}  // namespace wbmppi
