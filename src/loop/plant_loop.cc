#include "wbmppi/loop/plant_loop.h"

#include <utility>

namespace wbmppi {

PlantLoop::PlantLoop(const RobotStateView& state, RunMonitor& monitor,
                     const PlantLoopSettings& settings, PlantLoopParts parts, RunLog* log,
                     ProgressFn progress, const std::atomic<bool>* stop)
    : state_(state),
      monitor_(monitor),
      settings_(settings),
      parts_(std::move(parts)),
      log_(log),
      progress_(std::move(progress)),
      stop_(stop),
      t_start_(state.time()),
      t_end_(t_start_ + settings.duration_s) {}

bool PlantLoop::Stopped() {
  if (!stop_ || !stop_->load()) return false;
  monitor_.summary().interrupted = true;
  return true;
}

bool PlantLoop::Pass() {
  if (ended_) return false;
  ended_ = true;  // until the pass is through
  const double period = settings_.period_s;
  if (!settings_.stop_at_ticks && Stopped()) return false;
  if (!parts_.before_step(pass_)) return false;
  const double t = state_.time();
  if (t >= t_start_ + tick_ * period - 1e-9) {  // a control tick
    if (tick_ > 0) {
      const CommandStatus c = parts_.status();
      if (c.final_goal) monitor_.set_final_goal(*c.final_goal);
      const bool fell = monitor_.Update(state_, c.phase, c.completed);
      if (settings_.bounded && ((fell && settings_.stop_on_fall) || monitor_.Done())) return false;
      if (progress_) {
        const RunSummary& s = monitor_.summary();
        progress_(Progress{t, c.phase, s.phases_total, s.final_position_error_m, c.planning_ms});
      }
    }
    if (t_start_ + tick_ * period >= t_end_ - 1e-9) return false;
    if (settings_.stop_at_ticks && Stopped()) return false;
    if (!parts_.tick(tick_)) return false;
    if (log_) log_->Write(parts_.row());
    ++tick_;
    while (t >= t_start_ + tick_ * period - 1e-9) ++tick_;  // jumped over: skipped
  }
  parts_.step();
  ++pass_;
  ended_ = false;
  return true;
}

void RunPlantLoop(const RobotStateView& state, RunMonitor& monitor,
                  const PlantLoopSettings& settings, const PlantLoopParts& parts, RunLog* log,
                  const ProgressFn& progress, const std::atomic<bool>* stop) {
  PlantLoop loop(state, monitor, settings, parts, log, progress, stop);
  while (loop.Pass()) {
  }
}

}  // namespace wbmppi
