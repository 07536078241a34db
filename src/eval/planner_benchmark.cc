#include "wbmppi/eval/planner_benchmark.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "wbmppi/config/config_error.h"
#include "wbmppi/config/io_error.h"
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

// Times planning iterations of one planner and, after each, a raw replay of as many steps (the
// last round's sample controls from the same start state, once per round, on a pool of the same
// size, with no planner around them).
class IterationMeter {
 public:
  IterationMeter(Planner& planner, const MppiConfig& config)
      : owned_(planner),
        planner_(dynamic_cast<const SamplingPlanner&>(planner)),
        config_(config),
        m_(planner_.model()),
        rounds_(planner.rollouts_per_iteration() / config.samples),
        pool_(planner_.threads()) {
    for (int w = 0; w < pool_.size(); ++w) data_.emplace_back(mj_makeData(m_));
  }

  // One planning iteration from (qpos, qvel) at time t [s], then its raw replay; recorded unless
  // it is a warm-up iteration.
  void Measure(const double* qpos, const double* qvel, double t, bool record) {
    auto raw_round = [&](int worker, int n) {
      mjData* d = data_[worker].get();
      const mjData* s = planner_.start_state();
      d->time = s->time;
      mju_copy(d->qpos, s->qpos, m_->nq);
      mju_copy(d->qvel, s->qvel, m_->nv);
      mju_copy(d->qacc_warmstart, s->qacc_warmstart, m_->nv);
      const double* u = planner_.sample_controls(n);
      for (int k = 0; k < config_.horizon; ++k) {
        mju_copy(d->ctrl, u + k * m_->nu, m_->nu);
        mj_step(m_, d);
      }
    };
    const auto a = Clock::now();
    owned_.Iterate(qpos, qvel, t);
    const auto b = Clock::now();
    for (int round = 0; round < rounds_; ++round) pool_.ParallelFor(config_.samples, raw_round);
    const auto c = Clock::now();
    if (!record) return;
    plan_ms_.push_back(Ms(a, b));
    raw_ms_.push_back(Ms(b, c));
  }

  BenchmarkResult Result() const {
    BenchmarkResult r;
    r.samples = config_.samples;
    r.rollouts = owned_.rollouts_per_iteration();
    for (const auto& [name, e] : PlannerAlgorithmNames())
      if (e == config_.algorithm) r.algorithm = name;
    r.horizon = config_.horizon;
    r.knots = planner_.plan().knots();
    r.threads = planner_.threads();
    for (const auto& [name, e] : InterpolationNames())
      if (e == config_.interpolation) r.interpolation = name;
    r.iterations = static_cast<int>(plan_ms_.size());
    const double steps = static_cast<double>(r.rollouts) * config_.horizon;
    r.iteration_ms_p50 = Percentile(plan_ms_, 0.5);
    r.iteration_ms_p99 = Percentile(plan_ms_, 0.99);
    r.rate_hz = 1000.0 / r.iteration_ms_p50;
    r.planner_steps_per_s = steps * r.rate_hz;
    r.raw_steps_per_s = steps * 1000.0 / Percentile(raw_ms_, 0.5);
    r.efficiency = r.planner_steps_per_s / r.raw_steps_per_s;
    return r;
  }

 private:
  Planner& owned_;
  const SamplingPlanner& planner_;
  const MppiConfig& config_;
  const mjModel* m_;  // timestep = config.dt
  const int rounds_;  // rounds of N rollouts per iteration (refinements, robust models)
  ThreadPool pool_;
  std::vector<DataPtr> data_;
  std::vector<double> plan_ms_, raw_ms_;
};

}  // namespace

BenchmarkResult MeasurePlanner(const mjModel* model, Task& task, const MppiConfig& config,
                               int iterations, int warmup,
                               const std::vector<const mjModel*>& rollout_models) {
  std::unique_ptr<Planner> owned = MakePlanner(model, config, task, rollout_models);
  const mjModel* m = dynamic_cast<const SamplingPlanner&>(*owned).model();
  DataPtr start(mj_makeData(m));
  if (m->nkey > 0) mj_resetDataKeyframe(m, start.get(), 0);
  mj_forward(m, start.get());
  owned->ResetPlan(start->ctrl, start->time);
  IterationMeter meter(*owned, config);
  double t = start->time;
  for (int i = 0; i < warmup + iterations; ++i) {
    meter.Measure(start->qpos, start->qvel, t, i >= warmup);
    t += 1.0 / config.rate_hz;
  }
  return meter.Result();
}

BenchmarkResult MeasurePlannerOnStates(const mjModel* model, TaskProgram& task,
                                       const MppiConfig& config,
                                       const std::vector<PlanningStart>& starts,
                                       const double* ctrl0,
                                       const std::vector<const mjModel*>& rollout_models) {
  if (starts.empty()) throw IoError("bench --states: the run's log has no states to plan from");
  std::unique_ptr<Planner> owned = MakePlanner(model, config, task.cost(), rollout_models);
  owned->ResetPlan(ctrl0, starts.front().time);
  IterationMeter meter(*owned, config);
  for (const PlanningStart& s : starts) {
    if (static_cast<int>(s.qpos.size()) != model->nq ||
        static_cast<int>(s.qvel.size()) != model->nv)
      throw ConfigError(
          "bench --states: a logged state's size is not the planner model's (another config's "
          "run?)");
    task.Observe(s.qpos.data(), s.time);
    meter.Measure(s.qpos.data(), s.qvel.data(), s.time, true);
  }
  return meter.Result();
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
  j["iterations"] = r.iterations;
  j["rate_hz"] = r.rate_hz;
  j["iteration_ms_p50"] = r.iteration_ms_p50;
  j["iteration_ms_p99"] = r.iteration_ms_p99;
  j["raw_steps_per_s"] = r.raw_steps_per_s;
  j["planner_steps_per_s"] = r.planner_steps_per_s;
  j["efficiency"] = r.efficiency;
  return j.dump();
}

}  // namespace wbmppi
