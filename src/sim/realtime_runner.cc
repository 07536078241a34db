#include "wbmppi/sim/realtime_runner.h"

#include <array>
#include <chrono>
#include <thread>
#include <vector>

#include "wbmppi/config/config_error.h"
#include "wbmppi/sim/pacer.h"
#include "wbmppi/sim/run_monitor.h"
#include "wbmppi/sim/triple_buffer.h"

namespace wbmppi {

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// A plant state as handed to the planner.
struct StateSample {
  double time = 0;
  std::vector<double> qpos, qvel;
  int phase = 0;
};

// A plan as handed to the plant, with the data needed for the log and the latency.
struct PlanSample {
  Plan plan;
  int phase = 0;
  int completed = 0;
  std::array<double, 3> goal{};
  double cost_nominal = 0, cost_best = 0, planning_ms = 0;
  long iteration = -1;
};

}  // namespace

RealtimeRunner::RealtimeRunner(const RunConfig& config)
    : config_(config), plant_(config), stack_(BuildPlanningStack(config, plant_)) {
  if (config.estimator.enabled)
    throw ConfigError(
        "field 'estimator.enabled': the estimator runs in synchronous mode only (run.realtime: "
        "false)");
}

RealtimeRunner::~RealtimeRunner() = default;

RunSummary RealtimeRunner::Run(RunLog* log, const ProgressFn& progress,
                               const std::atomic<bool>* stop) {
  const RunSettings& rs = config_.run;
  const mjModel* m = plant_.model();
  const mjData* d = plant_.data();
  const double period = 1.0 / config_.planner.rate_hz;
  RunMonitor monitor(config_, plant_);
  RunSummary& s = monitor.summary();
  s.threads = stack_.planner->threads();

  StateSample initial_state{d->time, std::vector<double>(d->qpos, d->qpos + m->nq),
                            std::vector<double>(d->qvel, d->qvel + m->nv), 0};
  TripleBuffer<StateSample> states(initial_state);
  TripleBuffer<PlanSample> plans(PlanSample{stack_.planner->plan()});
  std::atomic<bool> done{false};
  const Clock::time_point wall0 = Clock::now();
  const double sim0 = d->time;

  // Planner thread: newest state -> iterate -> publish; paced at rate_hz.
  std::vector<double> latency_ms, iteration_ms;
  latency_ms.reserve(1 << 16);
  iteration_ms.reserve(1 << 16);
  long overruns = 0, iterations = 0;
  std::thread planner_thread([&] {
    Pacer pacer(period);
    while (!done.load(std::memory_order_acquire)) {
      states.Fetch();
      const StateSample& x = states.front();
      stack_.task->Observe(x.qpos.data(), x.time);
      const Clock::time_point a = Clock::now();
      const Plan& plan = stack_.planner->Iterate(x.qpos.data(), x.qvel.data(), x.time);
      const Clock::time_point b = Clock::now();
      PlanSample& out = plans.back();
      out.plan.CopyFrom(plan);
      out.phase = stack_.task->goals().index();
      out.completed = stack_.task->goals().completed();
      out.goal = stack_.task->Goal(x.qpos.data());
      out.cost_nominal = stack_.planner->nominal_cost();
      out.cost_best = stack_.planner->best_cost();
      out.planning_ms = Seconds(b - a) * 1e3;
      out.iteration = iterations;
      plans.Publish();
      ++iterations;
      iteration_ms.push_back(out.planning_ms);
      // Latency: the state's time to the plan being available, both on the plant clock.
      latency_ms.push_back((sim0 + Seconds(Clock::now() - wall0) - x.time) * 1e3);
      if (pacer.Wait()) ++overruns;
    }
  });

  // Plant thread (this one): wall-clock plant steps with the newest plan.
  const double dt = plant_.timestep();
  std::vector<double> u(m->nu);
  long step = 0;
  double next_log = sim0;
  double last_planning_ms = 0;
  const long steps = static_cast<long>(rs.duration_s / dt + 0.5);
  for (; step < steps; ++step) {
    if (stop && stop->load()) {
      s.interrupted = true;
      break;
    }
    std::this_thread::sleep_until(wall0 + std::chrono::duration_cast<Clock::duration>(
                                              std::chrono::duration<double>(step * dt)));
    plans.Fetch();
    const PlanSample& p = plans.front();
    if (d->time >= next_log - 1e-9) {
      next_log += period;
      if (log) {
        p.plan.Evaluate(d->time, u.data());
        LogRow row;
        row.time = d->time;
        row.phase = p.phase;
        row.goal = p.goal.data();
        row.qpos = d->qpos;
        row.qvel = d->qvel;
        row.ctrl = u.data();
        row.cost_nominal = p.cost_nominal;
        row.cost_best = p.cost_best;
        row.planning_ms = p.planning_ms;
        log->Write(row);
      }
      const bool fell = monitor.Update(plant_, p.phase, p.completed);
      last_planning_ms = p.planning_ms;
      if (progress)
        progress(Progress{d->time, p.phase, stack_.task->goals().size(), s.final_position_error_m,
                          last_planning_ms});
      if ((fell && rs.stop_on_fall) || monitor.Done()) break;
    }
    plant_.Step(p.plan);
    StateSample& x = states.back();
    x.time = d->time;
    std::copy(d->qpos, d->qpos + m->nq, x.qpos.begin());
    std::copy(d->qvel, d->qvel + m->nv, x.qvel.begin());
    states.Publish();
  }
  const double wall = Seconds(Clock::now() - wall0);
  done.store(true, std::memory_order_release);
  planner_thread.join();

  for (double ms : iteration_ms) monitor.AddPlanningTime(ms);
  RunSummary out = monitor.Finish();
  out.iterations = iterations;
  RealtimeStats rt;
  rt.achieved_rate_hz = wall > 0 ? iterations / wall : 0;
  rt.latency_ms_p50 = Percentile(latency_ms, 0.5);
  rt.latency_ms_p99 = Percentile(latency_ms, 0.99);
  rt.overruns = overruns;
  rt.realtime_factor = wall > 0 ? (d->time - sim0) / wall : 0;
  out.realtime = rt;
  return out;
}

}  // namespace wbmppi
