#include "progress_line.h"

#include <unistd.h>

#include <cstdio>

namespace wbmppi::app {

std::string Duration(double s) {
  if (s < 0) s = 0;
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof(buf), "%dh%02dm", int(s / 3600), int(s / 60) % 60);
  else
    std::snprintf(buf, sizeof(buf), "%dm%02ds", int(s / 60), int(s) % 60);
  return buf;
}

ProgressLine::ProgressLine(std::size_t total, std::string what)
    : total_(total),
      what_(std::move(what)),
      tty_(isatty(STDERR_FILENO)),
      t0_(std::chrono::steady_clock::now()),
      last_print_(t0_) {}

std::string ProgressLine::Text(const Progress& p, double el) const {
  const int width = 24;
  const int fill = total_ ? static_cast<int>(width * p.done / total_) : width;
  std::string line = "  [";
  line.append(fill, '#').append(width - fill, '.').append("] ");
  line += std::to_string(p.done) + "/" + std::to_string(total_) + " " + what_ + " done, ";
  line += std::to_string(p.running) + " running, ";
  if (p.queued) line += std::to_string(p.queued) + " queued, ";
  line += std::to_string(p.failed) + " failed  elapsed " + Duration(el) + "  left ";
  if (p.done) {
    line += '~';
    line += Duration(el / p.done * (total_ - p.done));
  } else {
    line += '?';
  }
  return line;
}

void ProgressLine::Update(const Progress& p) {
  const auto now = std::chrono::steady_clock::now();
  const bool changed = !printed_ || p.done != last_.done || p.failed != last_.failed;
  const bool moved = changed || p.running != last_.running || p.queued != last_.queued;
  const bool tick = now - last_print_ >= std::chrono::seconds(1);
  if (tty_ ? !(moved || tick) : !changed) return;
  const std::string line = Text(p, std::chrono::duration<double>(now - t0_).count());
  std::fprintf(stderr, tty_ ? "\r%s   " : "%s\n", line.c_str());
  std::fflush(stderr);
  last_ = p;
  last_print_ = now;
  printed_ = true;
}

void ProgressLine::Finish() {
  if (tty_ && printed_) std::fprintf(stderr, "\n");
}

}  // namespace wbmppi::app
