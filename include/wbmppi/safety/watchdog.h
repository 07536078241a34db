#pragma once
/// @file
/// Safety check: a message stream that has gone quiet.

namespace wbmppi {

/// Expired once more than timeout_s has passed since the last Feed. Never expired before the first
/// Feed (callers treat "never fed" as waiting). Times in seconds on one monotonic clock.
class Watchdog {
 public:
  /// Throws ConfigError for timeout_s <= 0.
  explicit Watchdog(double timeout_s);

  void Feed(double now) {
    last_ = now;
    fed_ = true;
  }
  bool Expired(double now) const { return fed_ && now - last_ > timeout_; }
  bool fed() const { return fed_; }
  double last() const { return last_; }
  double timeout() const { return timeout_; }

 private:
  double timeout_;
  double last_ = 0;
  bool fed_ = false;
};

}  // namespace wbmppi
