#include "wbmppi/loop/live_session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <string>

#include "wbmppi/config/config_error.h"
#include "wbmppi/plant/scene.h"

namespace wbmppi {

namespace {
using Clock = std::chrono::steady_clock;

std::string AlgorithmName(PlannerAlgorithm a) {
  for (const auto& [name, value] : PlannerAlgorithmNames())
    if (value == a) return name;
  return "?";
}
}  // namespace

LiveSession::LiveSession(const RunConfig& config)
    : config_(config),
      planner_config_(config.planner),
      loop_(config, LoopSettings{LoopClock::kWallClock, 0.05, false, kMaxHorizon}),
      stack_(loop_.stack()),
      planner_thread_(*loop_.planner_thread()) {
  const mjData* d = loop_.plant().data();
  const mjModel* m = loop_.plant().model();
  planner_config_.sigma = stack_.planner->noise_scale();
  planner_thread_.set_between_iterations([this] { BetweenIterations(); });
  // Snapshots at 100 Hz: plenty for drawing.
  snapshot_every_ = std::max(1, static_cast<int>(std::lround(0.01 / loop_.plant().timestep())));
  snapshot_.qpos.assign(d->qpos, d->qpos + m->nq);
  snapshot_.qvel.assign(d->qvel, d->qvel + m->nv);
  snapshot_.phases = stack_.task->goals().size();
  snapshot_.algorithm = AlgorithmName(planner_config_.algorithm);
  snapshot_.rollouts = stack_.planner->rollouts_per_iteration();
  snapshot_.terms = stack_.task->cost_term_names();
  for (std::size_t i = 0; i < snapshot_.terms.size(); ++i)
    snapshot_.weights.push_back(stack_.task->cost_weight(static_cast<int>(i)));
}

LiveSession::~LiveSession() {
  try {
    Stop();
  } catch (const std::exception&) {  // Stop() or Check() is where an error is reported
  }
}

void LiveSession::Start() {
  if (plant_thread_.joinable()) return;
  done_ = false;
  plant_thread_ = std::thread([this] {
    try {
      LoopHooks hooks;
      hooks.run_step = [this] { return RunStep(); };
      hooks.after_step = [this](const mjData* d, const PlanSample& p) { AfterStep(d, p); };
      loop_.Run(nullptr, nullptr, &done_, hooks);  // rethrows the planner thread's error
    } catch (...) {
      error_ = std::current_exception();
      failed_.store(true, std::memory_order_release);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    applied_cv_.notify_all();
  });
}

void LiveSession::Stop() {
  done_ = true;
  if (plant_thread_.joinable()) plant_thread_.join();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    applied_ = queued_;
    applied_cv_.notify_all();
  }
  if (error_) {
    std::exception_ptr e = error_;
    error_ = nullptr;
    std::rethrow_exception(e);
  }
}

void LiveSession::Check() {
  if (!failed_.load(std::memory_order_acquire) && !planner_thread_.failed()) return;
  Stop();  // rethrows
}

void LiveSession::Reject(const std::string& why) {
  std::lock_guard<std::mutex> lock(mutex_);
  snapshot_.message = why;
  ++snapshot_.rejected;
}

void LiveSession::Queue(std::function<void()> command) {
  std::lock_guard<std::mutex> lock(mutex_);
  commands_.push_back(std::move(command));
  ++queued_;
}

void LiveSession::WaitApplied() {
  std::unique_lock<std::mutex> lock(mutex_);
  const long target = queued_;
  applied_cv_.wait(lock, [&] {
    return applied_ >= target || done_ || failed_.load() || planner_thread_.failed();
  });
}

void LiveSession::MoveGoal(double dx, double dy) {
  Queue([this, dx, dy] {
    GoalSequence& g = stack_.task->mutable_goals();
    const auto& p = g.current().position;
    g.SetPosition(g.index(), p[0] + dx, p[1] + dy);
  });
}

void LiveSession::SetGoal(double x, double y) {
  Queue([this, x, y] {
    GoalSequence& g = stack_.task->mutable_goals();
    g.SetPosition(g.index(), x, y);
  });
}

void LiveSession::JumpPhase(int delta) {
  Queue([this, delta] {
    GoalSequence& g = stack_.task->mutable_goals();
    g.Jump(g.index() + delta);
  });
}

void LiveSession::ScaleWeight(int term, double factor) {
  Queue([this, term, factor] {
    const int terms = static_cast<int>(snapshot_.terms.size());
    if (term < 0 || term >= terms) return Reject("no cost term " + std::to_string(term));
    if (!stack_.task->SetCostWeight(term, stack_.task->cost_weight(term) * factor))
      Reject("cost weight factor " + std::to_string(factor) + " rejected: must be >= 0");
  });
}

void LiveSession::ScaleLambda(double factor) {
  Queue([this, factor] {
    if (!stack_.planner->SetTemperature(stack_.planner->temperature() * factor))
      Reject("lambda factor " + std::to_string(factor) + " rejected: lambda must stay > 0");
  });
}

void LiveSession::ScaleSigma(double factor) {
  Queue([this, factor] {
    if (!stack_.planner->ScaleNoise(factor))
      Reject("sigma factor " + std::to_string(factor) + " rejected: must be > 0");
  });
}

void LiveSession::SetSamples(int samples) {
  Queue([this, samples] {
    if (samples < 1 || samples > 100000)
      return Reject("samples " + std::to_string(samples) + " outside [1, 100000]");
    MppiConfig c = planner_config_;
    c.samples = samples;
    Rebuild(c);
  });
}

void LiveSession::SetHorizon(int steps) {
  Queue([this, steps] {
    if (steps < 2 || steps > kMaxHorizon)
      return Reject("horizon " + std::to_string(steps) + " outside [2, " +
                    std::to_string(kMaxHorizon) + "]");
    MppiConfig c = planner_config_;
    c.horizon = steps;
    c.knots = std::min(c.knots, c.horizon);
    Rebuild(c);
  });
}

void LiveSession::SetAlgorithm(const std::string& name) {
  Queue([this, name] {
    const auto& names = PlannerAlgorithmNames();
    std::string allowed;
    for (const auto& [n, a] : names) {
      if (name == n) {
        MppiConfig c = planner_config_;
        c.algorithm = a;
        return Rebuild(c);
      }
      allowed += (allowed.empty() ? "" : ", ") + std::string(n);
    }
    Reject("planner algorithm '" + name + "' unknown (allowed: " + allowed + ")");
  });
}

void LiveSession::CycleAlgorithm(int delta) {
  Queue([this, delta] {
    const auto& names = PlannerAlgorithmNames();
    const int n = static_cast<int>(names.size());
    int i = 0;
    while (i < n && names[i].second != planner_config_.algorithm) ++i;
    MppiConfig c = planner_config_;
    c.algorithm = names[((i + delta) % n + n) % n].second;
    Rebuild(c);
  });
}

void LiveSession::Rebuild(MppiConfig c) {
  // The current sigma and lambda (maybe changed live) carry over. A planner that cannot be built
  // from the new settings leaves the running one untouched.
  c.sigma = stack_.planner->noise_scale();
  if (stack_.planner->temperature() > 0) c.lambda = stack_.planner->temperature();
  std::unique_ptr<Planner> next;
  try {
    next = MakePlanner(stack_.model.get(), c, stack_.task->cost(), stack_.rollout_model_ptrs());
  } catch (const ConfigError& e) {
    return Reject(e.what());
  }
  next->AdoptPlan(stack_.planner->plan());
  planner_thread_.set_planner(*next);
  stack_.planner = std::move(next);
  planner_config_ = c;
}

void LiveSession::TogglePause() {
  std::lock_guard<std::mutex> lock(mutex_);
  paused_ = !paused_;
  ++queued_;
  ++applied_;
  applied_cv_.notify_all();
}

void LiveSession::StepOnce() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (paused_)
    steps_to_run_ += std::max(
        1,
        static_cast<int>(std::lround(1.0 / (config_.planner.rate_hz * loop_.plant().timestep()))));
}

LiveSnapshot LiveSession::Snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return snapshot_;
}

void LiveSession::BetweenIterations() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    batch_.swap(commands_);
  }
  for (auto& c : batch_) c();  // between iterations: the only place planner and task change
  const long n = static_cast<long>(batch_.size());
  batch_.clear();
  const Clock::time_point now = Clock::now();
  recent_.push_back(now);
  while (!recent_.empty() && now - recent_.front() > std::chrono::seconds(1)) recent_.pop_front();
  const Planner& planner = *stack_.planner;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    snapshot_.goal = stack_.task->Goal(planner_thread_.states().front().qpos.data());
    snapshot_.phase = stack_.task->goals().index();
    snapshot_.lambda = planner.temperature();
    snapshot_.sigma0 = planner.noise_scale().empty() ? 0 : planner.noise_scale()[0];
    snapshot_.samples = planner_config_.samples;
    snapshot_.horizon = planner_config_.horizon;
    snapshot_.algorithm = AlgorithmName(planner_config_.algorithm);
    snapshot_.rollouts = planner.rollouts_per_iteration();
    for (std::size_t i = 0; i < snapshot_.weights.size(); ++i)
      snapshot_.weights[i] = stack_.task->cost_weight(static_cast<int>(i));
    snapshot_.planning_hz = static_cast<double>(recent_.size());
    snapshot_.iterations = planner_thread_.iterations();
    const long planned = planner_thread_.samples_planned();
    snapshot_.samples_not_run_fraction =
        planned > 0 ? static_cast<double>(planner_thread_.samples_not_run()) / planned : 0.0;
    snapshot_.cost_nominal = planner.iteration() > 0 ? planner.nominal_cost() : 0;
    applied_ += n;
    snapshot_.commands_applied = applied_;
  }
  if (n) applied_cv_.notify_all();
}

bool LiveSession::RunStep() {
  std::lock_guard<std::mutex> lock(mutex_);
  snapshot_.paused = paused_;
  if (!paused_) return true;
  if (steps_to_run_ == 0) return false;
  --steps_to_run_;
  return true;
}

void LiveSession::AfterStep(const mjData* d, const PlanSample& p) {
  if (++steps_ % snapshot_every_ != 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  snapshot_.time = d->time;
  snapshot_.stale_plan_fraction =
      loop_.control_steps() > 0
          ? static_cast<double>(loop_.stale_steps()) / static_cast<double>(loop_.control_steps())
          : 0.0;
  if (const ModelIdentifier* id = loop_.identifier()) {
    const IdentifyEstimate& e = id->estimate();
    snapshot_.identifying = true;
    for (int i = 0; i < kIdentifiedParameters; ++i) {
      snapshot_.id_estimated[i] = e.estimated[i];
      snapshot_.id_identified[i] = e.identified[i];
      snapshot_.id_mean[i] = e.mean[i];
      snapshot_.id_std[i] = e.std[i];
    }
  }
  snapshot_.plan_knots = p.plan.knots();
  snapshot_.plan_span_s = p.plan.basis().times().back();
  std::copy(d->qpos, d->qpos + snapshot_.qpos.size(), snapshot_.qpos.begin());
  std::copy(d->qvel, d->qvel + snapshot_.qvel.size(), snapshot_.qvel.begin());
}

}  // namespace wbmppi
