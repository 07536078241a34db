#include "wbmppi/loop/plant_loop.h"

namespace wbmppi {

void RunPlantLoop(const SimulatedPlant& plant, RunMonitor& monitor,
                  const PlantLoopSettings& settings, const PlantLoopParts& parts, RunLog* log,
                  const ProgressFn& progress, const std::atomic<bool>* stop) {
  RunSummary& s = monitor.summary();
  const mjData* d = plant.data();
  const double t_start = d->time;
  const double t_end = t_start + settings.duration_s;
  const double period = settings.period_s;
  auto stopped = [&] {
    if (!stop || !stop->load()) return false;
    s.interrupted = true;
    return true;
  };
  long tick = 0;
  for (long pass = 0;; ++pass) {
    if (!settings.stop_at_ticks && stopped()) break;
    if (!parts.before_step(pass)) break;
    if (d->time >= t_start + tick * period - 1e-9) {  // a control tick
      if (tick > 0) {
        const CommandStatus c = parts.status();
        if (c.final_goal) monitor.set_final_goal(*c.final_goal);
        const bool fell = monitor.Update(plant, c.phase, c.completed);
        if (settings.bounded && ((fell && settings.stop_on_fall) || monitor.Done())) break;
        if (progress)
          progress(
              Progress{d->time, c.phase, s.phases_total, s.final_position_error_m, c.planning_ms});
      }
      if (t_start + tick * period >= t_end - 1e-9) break;
      if (settings.stop_at_ticks && stopped()) break;
      if (!parts.tick(tick)) break;
      if (log) log->Write(parts.row());
      ++tick;
    }
    parts.step();
  }
}

}  // namespace wbmppi
