#include "wbmppi/eval/planner_benchmark.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "wbmppi/eval/run_monitor.h"
#include "wbmppi/planner/mppi_planner.h"
#include "wbmppi/planner/sampling_planner.h"
#include "wbmppi/planner/thread_pool.h"
#include "wbmppi/plant/mujoco_model.h"

namespace wbmppi {

namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

}  // namespace

BenchmarkResult MeasurePlanner(const mjModel* model, Task& task, const MppiConfig& config,
                               int iterations, int warmup,
                               const std::vector<const mjModel*>& rollout_models) {
  std::unique_ptr<Planner> owned = MakePlanner(model, config, task, rollout_models);
  const SamplingPlanner& planner = dynamic_cast<const SamplingPlanner&>(*owned);
  const mjModel* m = planner.model();  // timestep = config.dt
  // Rounds of N rollouts per iteration (refinements of cem and annealed_mppi, robust models).
  const int rounds = owned->rollouts_per_iteration() / config.samples;
  DataPtr start(mj_makeData(m));
  if (m->nkey > 0) mj_resetDataKeyframe(m, start.get(), 0);
  mj_forward(m, start.get());
  owned->ResetPlan(start->ctrl, start->time);

  ThreadPool pool(planner.threads());
  std::vector<DataPtr> data;
  for (int w = 0; w < pool.size(); ++w) data.emplace_back(mj_makeData(m));
  // Replays the planner's own last N x T controls: the same steps, contacts included.
  auto raw_round = [&](int worker, int n) {
    mjData* d = data[worker].get();
    const mjData* s = planner.start_state();
    d->time = s->time;
    mju_copy(d->qpos, s->qpos, m->nq);
    mju_copy(d->qvel, s->qvel, m->nv);
    mju_copy(d->qacc_warmstart, s->qacc_warmstart, m->nv);
    const double* u = planner.sample_controls(n);
    for (int k = 0; k < config.horizon; ++k) {
      mju_copy(d->ctrl, u + k * m->nu, m->nu);
      mj_step(m, d);
    }
  };

  std::vector<double> plan_ms, raw_ms;
  double t = start->time;
  for (int i = 0; i < warmup + iterations; ++i) {
    const auto a = Clock::now();
    owned->Iterate(start->qpos, start->qvel, t);
    const auto b = Clock::now();
    for (int round = 0; round < rounds; ++round) pool.ParallelFor(config.samples, raw_round);
    const auto c = Clock::now();
    t += 1.0 / config.rate_hz;
    if (i < warmup) continue;
    plan_ms.push_back(Ms(a, b));
    raw_ms.push_back(Ms(b, c));
  }
  BenchmarkResult r;
  r.samples = config.samples;
  r.rollouts = owned->rollouts_per_iteration();
  for (const auto& [name, e] : PlannerAlgorithmNames())
    if (e == config.algorithm) r.algorithm = name;
  r.horizon = config.horizon;
  r.knots = planner.plan().knots();
  r.threads = planner.threads();
  for (const auto& [name, e] : InterpolationNames())
    if (e == config.interpolation) r.interpolation = name;
  const double steps = static_cast<double>(r.rollouts) * config.horizon;
  r.iteration_ms_p50 = Percentile(plan_ms, 0.5);
  r.iteration_ms_p99 = Percentile(plan_ms, 0.99);
  r.rate_hz = 1000.0 / r.iteration_ms_p50;
  r.planner_steps_per_s = steps * r.rate_hz;
  r.raw_steps_per_s = steps * 1000.0 / Percentile(raw_ms, 0.5);
  r.efficiency = r.planner_steps_per_s / r.raw_steps_per_s;
  return r;
}

std::string ToJson(const BenchmarkResult& r) {
  nlohmann::ordered_json j;
  j["algorithm"] = r.algorithm;
  j["samples"] = r.samples;
  j["rollouts"] = r.rollouts;
  j["horizon"] = r.horizon;
  j["knots"] = r.knots;
  j["interpolation"] = r.interpolation;
  j["threads"] = r.threads;
  j["rate_hz"] = r.rate_hz;
  j["iteration_ms_p50"] = r.iteration_ms_p50;
  j["iteration_ms_p99"] = r.iteration_ms_p99;
  j["raw_steps_per_s"] = r.raw_steps_per_s;
  j["planner_steps_per_s"] = r.planner_steps_per_s;
  j["efficiency"] = r.efficiency;
  return j.dump();
}

}  // namespace wbmppi
