#pragma once
/// @file
/// Videos of runs: frames made from log rows, either read back from log.csv (`wbmppi render`) or
/// handed over while the run writes them (`wbmppi run --video`). Both see the same text, so both
/// give the same frames (frames.txt lists a hash per frame).

#include <array>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "wbmppi/config/run_config.h"
#include "wbmppi/eval/log_reader.h"
#include "wbmppi/plant/mujoco_model.h"
#include "wbmppi/render/offscreen_renderer.h"
#include "wbmppi/render/video_writer.h"

namespace wbmppi {

/// Turns a time-ordered sequence of logged states into video frames: frame k (time t0 + k/fps)
/// shows the latest state logged at or before that time, with the goal and waypoints marked.
/// Must be constructed, fed and finished on one thread (it owns an OpenGL context).
class FrameMaker {
 public:
  /// @param mp4 video path; @param hashes frames.txt path ("" for none).
  FrameMaker(const RunConfig& config, const std::string& mp4, const std::string& hashes);
  void Add(const LoggedState& state);
  /// Renders the last pending frames and closes the video; returns the frame count.
  long Finish();
  const mjModel* model() const { return model_.get(); }

 private:
  void Emit(const LoggedState& s);
  RunConfig config_;
  ModelPtr model_;
  DataPtr data_;
  std::unique_ptr<OffscreenRenderer> renderer_;
  std::unique_ptr<VideoWriter> writer_;
  std::ofstream hashes_;
  Markers markers_;
  LoggedState prev_;
  bool have_prev_ = false;
  double t0_ = 0;
  long frame_ = 0;
  std::vector<std::uint8_t> rgb_;
};

/// `wbmppi run --video`: renders on its own thread from the rows the run logs; the run only
/// queues row text. Never blocks the caller beyond a queue push.
class VideoRecorder {
 public:
  /// @param defer render only once Finish() is called (rows are queued until then).
  VideoRecorder(const RunConfig& config, const std::string& header, const std::string& mp4,
                const std::string& hashes, bool defer = false);
  ~VideoRecorder();  ///< Finish()es
  void Push(const std::string& line);
  /// Waits for the queued rows to be rendered and closes the video; returns the frame count.
  long Finish();
  /// The render thread's error, if it failed (empty otherwise).
  std::string error() const;

 private:
  void Loop(RunConfig config, std::string header, std::string mp4, std::string hashes);
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::string> queue_;
  bool done_ = false;
  bool defer_ = false;
  long frames_ = 0;
  std::string error_;
  std::thread thread_;
};

/// Renders RUN_DIR (config.yaml + log.csv) to `mp4` (+ RUN_DIR/frames.txt unless hashes is "").
long RenderRun(const std::string& run_dir, const std::string& mp4, const std::string& hashes,
               const std::vector<std::string>& overrides = {});

}  // namespace wbmppi
