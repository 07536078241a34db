#include "wbmppi/loop/realtime_runner.h"

#include <vector>

#include "wbmppi/eval/run_monitor.h"
#include "wbmppi/loop/observation_delay.h"
#include "wbmppi/loop/planner_thread.h"
#include "wbmppi/loop/wall_clock.h"

namespace wbmppi {

RealtimeRunner::RealtimeRunner(const RunConfig& config)
    : config_(config), plant_(config), stack_(BuildPlanningStack(config, plant_)) {
  if (config.estimator.enabled)
    estimation_ = std::make_unique<EstimationLoop>(
        plant_.model(), plant_.robot(), stack_.model.get(),
        RobotDescription::FromModel(stack_.model.get(), config.robot, "planner"),
        *stack_.from_plant, config.estimator, plant_.data());
}

RealtimeRunner::~RealtimeRunner() = default;

RunSummary RealtimeRunner::Run(RunLog* log, const ProgressFn& progress,
                               const std::atomic<bool>* stop) {
  const RunSettings& rs = config_.run;
  const mjModel* m = plant_.model();
  const mjData* d = plant_.data();
  const double period = 1.0 / config_.planner.rate_hz;
  RunMonitor monitor(config_.run, stack_.task->scoring(), config_.planner.seed, plant_);
  RunSummary& s = monitor.summary();
  s.threads = stack_.planner->threads();
  s.rollouts_per_step = stack_.planner->rollouts_per_iteration();

  // The planner sees the estimate with the estimator in the loop, else the plant's truth (both in
  // the planner model's layout: the truth through StateMap, the plant's own arrays when the layouts
  // agree), either plant.perturb.state_delay_s late.
  MappedState seen(*stack_.from_plant);
  auto source = [&] {
    if (estimation_) return StateView{estimation_->qpos(), estimation_->qvel()};
    seen.Set(d->qpos, d->qvel);
    return StateView{seen.qpos(), seen.qvel()};
  };
  const int nq = stack_.model->nq, nv = stack_.model->nv;
  const int delay = plant_.state_delay_steps();
  const StateView first = source();
  ObservationDelay observed(delay, nq, nv, first.qpos, first.qvel);
  auto planner_state = [&] {
    return delay ? StateView{observed.qpos(), observed.qvel()} : source();
  };
  StateSample initial;
  initial.time = d->time;
  initial.qpos.assign(first.qpos, first.qpos + nq);
  initial.qvel.assign(first.qvel, first.qvel + nv);
  const double dt = plant_.timestep();
  WallClock clock(dt);
  const double sim0 = d->time;
  // Latency: the state's time to the plan being available, both on the plant clock.
  PlannerThread planner(*stack_.planner, *stack_.task, config_.planner.rate_hz, initial,
                        [&] { return sim0 + clock.Elapsed(); });
  const CompensationConfig& comp = config_.planner.compensation;
  planner.set_compensation(comp, stack_.model.get(), config_.planner.dt);
  const double lead = comp.command_lead_s();
  TripleBuffer<StateSample>& states = planner.states();
  TripleBuffer<PlanSample>& plans = planner.plans();
  planner.Start();

  // Plant thread (this one): wall-clock plant steps with the newest plan.
  std::vector<double> u(m->nu);
  double est[10];
  double next_log = sim0;
  const long steps = static_cast<long>(rs.duration_s / dt + 0.5);
  for (long step = 0; step < steps && !planner.failed(); ++step) {
    if (stop && stop->load()) {
      s.interrupted = true;
      break;
    }
    clock.WaitForStep(step);
    plans.Fetch();
    const PlanSample& p = plans.front();
    if (d->time >= next_log - 1e-9) {
      next_log += period;
      if (log) {
        if (estimation_) estimation_->TrunkState(est);
        LogRow row = MakeLogRow(d, p, u.data(), estimation_ ? est : nullptr);
        row.applied = plant_.next_applied_ctrl();
        log->Write(row);
      }
      const bool fell = monitor.Update(plant_, p.phase, p.completed);
      if (progress)
        progress(
            Progress{d->time, p.phase, s.phases_total, s.final_position_error_m, p.planning_ms});
      if ((fell && rs.stop_on_fall) || monitor.Done()) break;
    }
    plant_.Step(p.plan, lead);
    if (estimation_) estimation_->AfterStep(m, d);
    if (delay) {
      const StateView now = source();
      observed.Push(now.qpos, now.qvel);
    }
    StateSample& x = states.back();
    x.time = d->time;
    const StateView ps = planner_state();
    std::copy(ps.qpos, ps.qpos + nq, x.qpos.begin());
    std::copy(ps.qvel, ps.qvel + nv, x.qvel.begin());
    states.Publish();
  }
  const double wall = clock.Elapsed();
  planner.Stop();  // rethrows an error raised on the planner thread

  for (double ms : planner.iteration_ms()) monitor.AddPlanningTime(ms);
  RunSummary out = monitor.Finish();
  out.iterations = planner.iterations();
  RealtimeStats rt;
  rt.achieved_rate_hz = wall > 0 ? planner.iterations() / wall : 0;
  rt.latency_ms_p50 = Percentile(planner.latency_ms(), 0.5);
  rt.latency_ms_p99 = Percentile(planner.latency_ms(), 0.99);
  rt.overruns = planner.overruns();
  rt.realtime_factor = wall > 0 ? (d->time - sim0) / wall : 0;
  out.realtime = rt;
  if (estimation_) out.estimation = estimation_->Stats();
  return out;
}

}  // namespace wbmppi
