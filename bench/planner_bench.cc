// One planning iteration at the paper's configuration (N 30, T 40, cubic K 4, Go1 flat walk), and
// the raw mj_step throughput of the same planner model over the same N x T steps, for the
// efficiency ratio; and one window of the online identifier (identify.*, all four parameters, on
// the plant model), which runs beside the planner every 10 ms.
//   ./build/bench/planner_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "wbmppi/identify/model_identifier.h"
#include "wbmppi/planner/mppi_planner.h"
#include "wbmppi/planner/thread_pool.h"
#include "wbmppi/plant/mujoco_model.h"
#include "wbmppi/task/walk_task.h"

namespace wbmppi {
namespace {

ModelPtr Model() {
  return LoadModel(std::string(WBMPPI_SOURCE_DIR) + "/models/go1/flat_planner.xml", "planner");
}

WalkTaskConfig TrotTo(double x) {
  WalkTaskConfig c;
  GoalPhase g;
  g.position = {x, 0.0, 0.27};
  g.gait = GaitKind::kTrot;
  g.speed = 0.4;
  c.goals = {g};
  return c;
}

void BM_PlanningIteration(benchmark::State& state) {
  ModelPtr m = Model();
  WalkTask task(m.get(), TrotTo(1.0), 40);
  MppiConfig c;                // paper defaults: N 30, T 40, cubic, K 4
  c.sigma = {0.06, 0.2, 0.2};  // the Go1's: hip, thigh, calf [rad]
  c.threads = static_cast<int>(state.range(0));
  MppiPlanner planner(m.get(), c, task);
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  planner.ResetPlan(d->ctrl, 0.0);
  double t = 0;
  for (auto _ : state) {
    planner.Iterate(d->qpos, d->qvel, t);
    t += 0.01;
  }
  state.counters["rate_hz"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
  state.counters["steps_per_s"] =
      benchmark::Counter(state.iterations() * c.samples * c.horizon, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PlanningIteration)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The same 30 x 40 steps from the same start state with constant controls and no planner around
// them.
void BM_RawRollouts(benchmark::State& state) {
  ModelPtr m = Model();
  ThreadPool pool(static_cast<int>(state.range(0)));
  DataPtr start(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), start.get(), 0);
  std::vector<DataPtr> data;
  for (int w = 0; w < pool.size(); ++w) data.emplace_back(mj_makeData(m.get()));
  auto body = [&](int worker, int) {
    mjData* d = data[worker].get();
    mj_resetDataKeyframe(m.get(), d, 0);
    for (int k = 0; k < 40; ++k) mj_step(m.get(), d);
  };
  for (auto _ : state) pool.ParallelFor(30, body);
  state.counters["steps_per_s"] =
      benchmark::Counter(state.iterations() * 30 * 40, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RawRollouts)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// One identification window: 5 plant steps of a recorded stream (the Go1 swinging its joints about
// the keyframe on the plant model), fed to an identifier of payload, gain scale, floor friction
// and delay: 5 parameter writes and 5 rollouts of 5 plant steps.
void BM_IdentifierWindow(benchmark::State& state) {
  ModelPtr m = LoadModel(std::string(WBMPPI_SOURCE_DIR) + "/models/go1/flat_plant.xml", "plant");
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  IdentifyConfig config;
  config.enabled = true;
  config.threads = static_cast<int>(state.range(0));
  // reads_estimate 1: the windows marginalised over the start state's errors (6 more rollouts).
  ModelIdentifier identifier(m.get(), 1, config, d->ctrl, state.range(1) == 1);
  identifier.Reset(d->qpos, d->qvel, d->time);
  std::vector<double> home(d->ctrl, d->ctrl + m->nu), stream;
  const int row = m->nu + m->nq + m->nv + 1;
  for (int k = 0; k < 500; ++k) {
    for (int i = 0; i < m->nu; ++i) d->ctrl[i] = home[i] + 0.2 * std::sin(6.0 * d->time + i);
    stream.insert(stream.end(), d->ctrl, d->ctrl + m->nu);
    mj_step(m.get(), d.get());
    stream.insert(stream.end(), d->qpos, d->qpos + m->nq);
    stream.insert(stream.end(), d->qvel, d->qvel + m->nv);
    stream.push_back(d->time);
  }
  int k = 0;
  for (auto _ : state)
    for (int s = 0; s < config.window_steps; ++s, k = (k + 1) % 500) {
      const double* r = &stream[static_cast<std::size_t>(k) * row];
      identifier.Step(r, r + m->nu, r + m->nu + m->nq, r[row - 1]);
    }
  state.counters["windows_per_s"] =
      benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_IdentifierWindow)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "reads_estimate"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace wbmppi

BENCHMARK_MAIN();
