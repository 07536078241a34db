#include "wbmppi/loop/live_session.h"

#include <algorithm>
#include <chrono>
#include <deque>
#include <string>

#include "wbmppi/config/config_error.h"
#include "wbmppi/loop/observation_delay.h"
#include "wbmppi/loop/pacer.h"
#include "wbmppi/loop/wall_clock.h"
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
      plant_(config),
      stack_(BuildPlanningStack(config, plant_, kMaxHorizon)) {
  if (config.estimator.enabled)
    throw ConfigError("field 'estimator.enabled': the viewer plans from the plant's state");
  const mjData* d = plant_.data();
  const mjModel* m = plant_.model();
  planner_config_.sigma = stack_.planner->noise_scale();
  MappedState mapped(*stack_.from_plant);  // the planner model's layout
  mapped.Set(d->qpos, d->qvel);
  StateSample initial;
  initial.time = d->time;
  initial.qpos.assign(mapped.qpos(), mapped.qpos() + stack_.model->nq);
  initial.qvel.assign(mapped.qvel(), mapped.qvel() + stack_.model->nv);
  planner_thread_ = std::make_unique<PlannerThread>(*stack_.planner, *stack_.task,
                                                    config.planner.rate_hz, initial);
  planner_thread_->set_between_iterations([this] { BetweenIterations(); });
  snapshot_.qpos.assign(d->qpos, d->qpos + m->nq);
  snapshot_.qvel.assign(d->qvel, d->qvel + m->nv);
  snapshot_.phases = stack_.task->goals().size();
  snapshot_.algorithm = AlgorithmName(planner_config_.algorithm);
  snapshot_.rollouts = stack_.planner->rollouts_per_iteration();
  snapshot_.terms = stack_.task->cost_term_names();
  for (std::size_t i = 0; i < snapshot_.terms.size(); ++i)
    snapshot_.weights.push_back(stack_.task->cost_weight(static_cast<int>(i)));
}

LiveSession::~LiveSession() { Stop(); }

void LiveSession::Start() {
  if (plant_thread_.joinable()) return;
  done_ = false;
  planner_thread_->Start();
  plant_thread_ = std::thread([this] { PlantLoop(); });
}

void LiveSession::Stop() {
  done_ = true;
  if (plant_thread_.joinable()) plant_thread_.join();
  try {
    planner_thread_->Stop();
  } catch (const std::exception& e) {
    Reject(std::string("planner thread stopped: ") + e.what());
  }
  std::lock_guard<std::mutex> lock(mutex_);
  applied_ = queued_;
  applied_cv_.notify_all();
}

void LiveSession::Check() {
  if (!planner_thread_->failed()) return;
  done_ = true;
  if (plant_thread_.joinable()) plant_thread_.join();
  planner_thread_->Stop();  // rethrows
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
  applied_cv_.wait(lock, [&] { return applied_ >= target || done_ || planner_thread_->failed(); });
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
  planner_thread_->set_planner(*next);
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
        1, static_cast<int>(std::lround(1.0 / (config_.planner.rate_hz * plant_.timestep()))));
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
    snapshot_.goal = stack_.task->Goal(planner_thread_->states().front().qpos.data());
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
    snapshot_.iterations = planner_thread_->iterations();
    snapshot_.cost_nominal = planner.iteration() > 0 ? planner.nominal_cost() : 0;
    applied_ += n;
    snapshot_.commands_applied = applied_;
  }
  if (n) applied_cv_.notify_all();
}

void LiveSession::PlantLoop() {
  const mjModel* m = plant_.model();
  const mjData* d = plant_.data();
  const double dt = plant_.timestep();
  // A stalled loop (a paused process, a slow frame) restarts its schedule instead of racing.
  WallClock clock(dt, 0.05);
  long step = 0, tick = 0;
  // The planner sees the plant's state plant.perturb.state_delay_s late.
  const int delay = plant_.state_delay_steps();
  ObservationDelay observed(delay, m->nq, m->nv, d->qpos, d->qvel);
  MappedState mapped(*stack_.from_plant);  // the planner model's layout
  const int nq = stack_.model->nq, nv = stack_.model->nv;
  while (!done_) {
    bool run = true;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (paused_) {
        run = steps_to_run_ > 0;
        if (run) --steps_to_run_;
      }
      snapshot_.paused = paused_;
    }
    if (run) {
      TripleBuffer<PlanSample>& plans = planner_thread_->plans();
      plans.Fetch();
      plant_.Step(plans.front().plan);
      TripleBuffer<StateSample>& states = planner_thread_->states();
      StateSample& x = states.back();
      x.time = d->time;
      if (delay) observed.Push(d->qpos, d->qvel);
      mapped.Set(delay ? observed.qpos() : d->qpos, delay ? observed.qvel() : d->qvel);
      std::copy(mapped.qpos(), mapped.qpos() + nq, x.qpos.begin());
      std::copy(mapped.qvel(), mapped.qvel() + nv, x.qvel.begin());
      states.Publish();
      if (++step % 5 == 0) {  // 100 Hz is plenty for drawing
        std::lock_guard<std::mutex> lock(mutex_);
        snapshot_.time = d->time;
        snapshot_.plan_knots = plans.front().plan.knots();
        snapshot_.plan_span_s = plans.front().plan.basis().times().back();
        std::copy(d->qpos, d->qpos + m->nq, snapshot_.qpos.begin());
        std::copy(d->qvel, d->qvel + m->nv, snapshot_.qvel.begin());
      }
    }
    clock.WaitForStep(++tick);
  }
}

}  // namespace wbmppi
