#include "wbmppi/loop/planner_thread.h"

#include <chrono>

#include "wbmppi/eval/run_monitor.h"
#include "wbmppi/loop/pacer.h"

namespace wbmppi {

namespace {
using Clock = std::chrono::steady_clock;
constexpr std::size_t kRecordCapacity = 1 << 16;  // iterations recorded without reallocating
}  // namespace

PlannerThread::PlannerThread(Planner& planner, TaskProgram& task, double rate_hz,
                             const StateSample& initial, std::function<double()> plant_clock)
    : epochs_(planner, task),
      period_s_(1.0 / rate_hz),
      plant_clock_(std::move(plant_clock)),
      states_(initial),
      plans_(PlanSample(planner.plan(), PathValues(planner))) {
  iteration_ms_.reserve(kRecordCapacity);
  if (plant_clock_) latency_ms_.reserve(kRecordCapacity);
}

PlannerThread::~PlannerThread() {
  done_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

void PlannerThread::Start() {
  if (thread_.joinable()) return;
  done_.store(false, std::memory_order_release);
  thread_ = std::thread([this] {
    try {
      Loop();
    } catch (...) {
      error_ = std::current_exception();
      failed_.store(true, std::memory_order_release);
    }
  });
}

void PlannerThread::Stop() {
  done_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  if (error_) {
    std::exception_ptr e = error_;
    error_ = nullptr;
    std::rethrow_exception(e);
  }
}

void PlannerThread::Loop() {
  Pacer pacer(period_s_);
  double running_s = 0;
  while (!done_.load(std::memory_order_acquire)) {
    if (hook_) hook_();
    states_.Fetch();
    const StateSample& x = states_.front();
    if (x.epoch == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      pacer.Reset();
      continue;
    }
    const Clock::time_point a = Clock::now();
    Planner& planner = epochs_.planner();
    const double budget = planner.time_budget();
    planner.set_deadline(budget > 0 ? a + std::chrono::duration_cast<Clock::duration>(
                                              std::chrono::duration<double>(budget * period_s_))
                                    : Clock::time_point::max());
    PlanSample& out = plans_.back();
    epochs_.Plan(x, latency_mean_s_, &out);
    const int not_run = planner.samples_not_run();
    if (not_run > 0) cut_iterations_.fetch_add(1, std::memory_order_relaxed);
    samples_not_run_.fetch_add(not_run, std::memory_order_relaxed);
    samples_planned_.fetch_add(planner.samples_planned(), std::memory_order_relaxed);
    ahead_s_.store(epochs_.ahead_s(), std::memory_order_relaxed);
    plans_.Publish();
    iterations_.fetch_add(1, std::memory_order_relaxed);
    if (iteration_ms_.size() < iteration_ms_.capacity()) iteration_ms_.push_back(out.planning_ms);
    if (plant_clock_) {
      const double latency = plant_clock_() - x.time;
      if (latency_ms_.size() < latency_ms_.capacity()) latency_ms_.push_back(latency * 1e3);
      const double s = epochs_.compensation().latency_smoothing;
      latency_mean_s_ = latency_mean_s_ < 0 ? latency : s * latency_mean_s_ + (1 - s) * latency;
    }
    if (pacer.Wait()) overruns_.fetch_add(1, std::memory_order_relaxed);
    running_s += std::chrono::duration<double>(Clock::now() - a).count();
    rate_hz_.store(running_s > 0 ? iterations_.load() / running_s : 0, std::memory_order_relaxed);
  }
}

RealtimeStats RealtimeStatsOf(const PlannerThread& thread, double wall_s, double covered_s,
                              long control_steps, long stale_steps) {
  RealtimeStats rt;
  rt.achieved_rate_hz = wall_s > 0 ? thread.iterations() / wall_s : 0;
  rt.latency_ms_p50 = Percentile(thread.latency_ms(), 0.5);
  rt.latency_ms_p99 = Percentile(thread.latency_ms(), 0.99);
  rt.overruns = thread.overruns();
  rt.control_steps = control_steps;
  rt.stale_plan_steps = stale_steps;
  rt.cut_iterations = thread.cut_iterations();
  rt.samples_not_run = thread.samples_not_run();
  rt.samples_planned = thread.samples_planned();
  rt.realtime_factor = wall_s > 0 ? covered_s / wall_s : 0;
  return rt;
}

}  // namespace wbmppi
