#pragma once
/// @file
/// MP4 (H.264) encoding of RGB frames by an ffmpeg child process.

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace wbmppi {

class VideoWriter {
 public:
  /// Starts `ffmpeg` writing `path`. Throws IoError if ffmpeg cannot be started.
  VideoWriter(const std::string& path, int width, int height, double fps, int crf);
  ~VideoWriter();  ///< Close()s
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Appends one frame (width * height * 3 bytes, RGB, top row first).
  void Write(const std::vector<std::uint8_t>& rgb);
  /// Finishes the file; returns true if ffmpeg succeeded.
  bool Close();
  long frames() const { return frames_; }

 private:
  std::FILE* pipe_ = nullptr;
  std::size_t frame_bytes_ = 0;
  long frames_ = 0;
};

/// 64-bit FNV-1a of a frame: frames.txt lists one per frame so renders can be compared exactly.
std::uint64_t FrameHash(const std::vector<std::uint8_t>& rgb);

}  // namespace wbmppi
