#pragma once
// The progress line of `wbmppi eval` and `wbmppi sweep` (local or on Slurm): done / running /
// failed of a known number of runs, elapsed time and an estimate of the time left.

#include <chrono>
#include <cstddef>
#include <string>

namespace wbmppi::app {

/// Counts of a batch of runs at one moment.
struct Progress {
  std::size_t done = 0;     ///< ended, successfully or not (failed included)
  std::size_t running = 0;  ///< started and not ended
  std::size_t queued = 0;   ///< waiting for a slot (a Slurm array's pending tasks)
  std::size_t failed = 0;   ///< ended without a finished run
};

/// Prints progress to stderr: on a terminal one line rewritten in place, otherwise (a log, CI) one
/// line each time `done` or `failed` changes. The time left is the elapsed time per ended run times
/// the runs not yet ended: a throughput estimate, fine for runs of similar length.
class ProgressLine {
 public:
  /// `total`: the runs of this batch; `what`: their name in the line ("runs", "trials").
  ProgressLine(std::size_t total, std::string what);

  /// Shows `p` (printed only when it changed, or on a terminal when a second has passed).
  void Update(const Progress& p);

  /// Ends the line on a terminal (call once, after the last Update).
  void Finish();

  /// The line itself, without a carriage return or newline (exposed for tests).
  std::string Text(const Progress& p, double elapsed_s) const;

 private:
  std::size_t total_;
  std::string what_;
  bool tty_;
  std::chrono::steady_clock::time_point t0_, last_print_;
  Progress last_{};
  bool printed_ = false;
};

/// "1m05s", or "2h03m" from an hour on.
std::string Duration(double seconds);

}  // namespace wbmppi::app
