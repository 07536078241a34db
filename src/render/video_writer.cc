#include "wbmppi/render/video_writer.h"

#include <stdexcept>

#include "wbmppi/config/io_error.h"

namespace wbmppi {

namespace {
std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps, int crf)
    : frame_bytes_(static_cast<std::size_t>(width) * height * 3) {
  // yuv420p needs even sizes: pad by one pixel if odd.
  const std::string cmd = "ffmpeg -loglevel error -y -f rawvideo -pix_fmt rgb24 -s " +
                          std::to_string(width) + "x" + std::to_string(height) + " -r " +
                          std::to_string(fps) +
                          " -i - -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -preset veryfast "
                          "-crf " +
                          std::to_string(crf) + " -pix_fmt yuv420p " + Quote(path);
  pipe_ = popen(cmd.c_str(), "w");
  if (!pipe_) throw IoError("video: cannot start ffmpeg (apt-get install ffmpeg)");
}

VideoWriter::~VideoWriter() { Close(); }

void VideoWriter::Write(const std::vector<std::uint8_t>& rgb) {
  if (!pipe_ || rgb.size() != frame_bytes_) throw IoError("video: bad frame");
  if (std::fwrite(rgb.data(), 1, rgb.size(), pipe_) != rgb.size())
    throw IoError("video: ffmpeg stopped accepting frames");
  ++frames_;
}

bool VideoWriter::Close() {
  if (!pipe_) return true;
  const int status = pclose(pipe_);
  pipe_ = nullptr;
  return status == 0;
}

std::uint64_t FrameHash(const std::vector<std::uint8_t>& rgb) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::uint8_t b : rgb) {
    h ^= b;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace wbmppi
