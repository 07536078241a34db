#include "wbmppi/safety/safety_supervisor.h"

namespace wbmppi {

namespace {
constexpr std::size_t kMaxTransitions = 4096;
}

const char* ModeName(SafetyMode mode) {
  switch (mode) {
    case SafetyMode::kWaiting:
      return "waiting";
    case SafetyMode::kRunning:
      return "running";
    case SafetyMode::kHold:
      return "hold";
    case SafetyMode::kDamping:
      return "damping";
    case SafetyMode::kStopped:
      return "stopped";
  }
  return "?";
}

SafetySupervisor::SafetySupervisor(const SafetyConfig& config) : config_(config) {
  transitions_.reserve(kMaxTransitions);
}

void SafetySupervisor::Enter(double now, SafetyMode to, const char* reason) {
  if (to == mode_) return;
  if (transitions_.size() < kMaxTransitions) transitions_.push_back({now, mode_, to, reason});
  ++transition_count_;
  mode_ = to;
  if (to == SafetyMode::kHold) hold_since_ = now;
}

SafetyMode SafetySupervisor::Update(double now, bool have_state, bool stale, bool tilted) {
  const bool fresh = have_state && !stale;
  switch (mode_) {
    case SafetyMode::kStopped:
      break;
    case SafetyMode::kWaiting:
      if (fresh && tilted)
        Enter(now, SafetyMode::kDamping, "tilt");
      else if (fresh)
        Enter(now, SafetyMode::kRunning, "first state");
      break;
    case SafetyMode::kRunning:
      if (tilted && fresh)
        Enter(now, SafetyMode::kDamping, "tilt");
      else if (!fresh)
        Enter(now, SafetyMode::kHold, "state stale");
      break;
    case SafetyMode::kHold:
      if (fresh && tilted)
        Enter(now, SafetyMode::kDamping, "tilt");
      else if (fresh)
        Enter(now, SafetyMode::kRunning, "state back");
      else if (now - hold_since_ > config_.hold_s)
        Enter(now, SafetyMode::kDamping, "state stale past hold_s");
      break;
    case SafetyMode::kDamping:
      if (resume_requested_ && fresh && !tilted) Enter(now, SafetyMode::kRunning, "resume");
      break;
  }
  resume_requested_ = false;
  return mode_;
}

void SafetySupervisor::RequestDamp(double now) {
  if (mode_ != SafetyMode::kStopped) Enter(now, SafetyMode::kDamping, "damp command");
}

void SafetySupervisor::RequestStop(double now) { Enter(now, SafetyMode::kStopped, "stop command"); }

}  // namespace wbmppi
