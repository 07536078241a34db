#include "wbmppi/sim/live_session.h"

#include <algorithm>
#include <chrono>
#include <deque>

#include "wbmppi/config/config_error.h"
#include "wbmppi/sim/pacer.h"
#include "wbmppi/sim/scene.h"

namespace wbmppi {

namespace {
using Clock = std::chrono::steady_clock;
}

LiveSession::LiveSession(const RunConfig& config) : config_(config), plant_(config) {
  if (config.estimator.enabled)
    throw ConfigError("field 'estimator.enabled': the viewer plans from the plant's state");
  model_ = LoadScene(config.model.planner, "planner", config.scene);
  ApplySolver(model_.get(), config.model.planner_solver);
  CheckCompatible(model_.get(), plant_.model());
  task_ = std::make_unique<WalkTask>(model_.get(), config.task, kMaxHorizon);
  planner_ = std::make_unique<MppiPlanner>(model_.get(), config.planner, *task_);
  planner_->ResetPlan(plant_.data()->ctrl, plant_.time());
  const mjData* d = plant_.data();
  const mjModel* m = plant_.model();
  states_ = std::make_unique<TripleBuffer<StateSample>>(
      StateSample{d->time, std::vector<double>(d->qpos, d->qpos + m->nq),
                  std::vector<double>(d->qvel, d->qvel + m->nv)});
  plans_ = std::make_unique<TripleBuffer<PlanSample>>(PlanSample{planner_->plan()});
  snapshot_.qpos.assign(d->qpos, d->qpos + m->nq);
  snapshot_.qvel.assign(d->qvel, d->qvel + m->nv);
  snapshot_.phases = task_->goals().size();
  for (const WalkCostTerm& t : config.task.costs) {
    snapshot_.weights.push_back(t.weight);
    for (const auto& [name, kind] : WalkResidualNames())
      if (kind == t.residual) snapshot_.terms.push_back(name);
  }
}

LiveSession::~LiveSession() { Stop(); }

void LiveSession::Start() {
  if (plant_thread_.joinable()) return;
  done_ = false;
  planner_thread_ = std::thread([this] { PlannerLoop(); });
  plant_thread_ = std::thread([this] { PlantLoop(); });
}

void LiveSession::Stop() {
  done_ = true;
  if (plant_thread_.joinable()) plant_thread_.join();
  if (planner_thread_.joinable()) planner_thread_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  applied_ = queued_;
  applied_cv_.notify_all();
}

void LiveSession::Queue(std::function<void()> command) {
  std::lock_guard<std::mutex> lock(mutex_);
  commands_.push_back(std::move(command));
  ++queued_;
}

void LiveSession::WaitApplied() {
  std::unique_lock<std::mutex> lock(mutex_);
  const long target = queued_;
  applied_cv_.wait(lock, [&] { return applied_ >= target || done_; });
}

void LiveSession::MoveGoal(double dx, double dy) {
  Queue([this, dx, dy] {
    GoalSequence& g = task_->mutable_goals();
    const auto& p = g.current().position;
    g.SetPosition(g.index(), p[0] + dx, p[1] + dy);
  });
}

void LiveSession::SetGoal(double x, double y) {
  Queue([this, x, y] { task_->mutable_goals().SetPosition(task_->goals().index(), x, y); });
}

void LiveSession::JumpPhase(int delta) {
  Queue([this, delta] { task_->mutable_goals().Jump(task_->goals().index() + delta); });
}

void LiveSession::ScaleWeight(int term, double factor) {
  Queue([this, term, factor] {
    const auto& costs = task_->config().costs;
    if (term < 0 || term >= static_cast<int>(costs.size())) return;
    task_->set_cost_weight(term, costs[term].weight * factor);
  });
}

void LiveSession::ScaleLambda(double factor) {
  Queue([this, factor] { planner_->set_lambda(planner_->config().lambda * factor); });
}

void LiveSession::ScaleSigma(double factor) {
  Queue([this, factor] { planner_->scale_sigma(factor); });
}

void LiveSession::SetSamples(int samples) {
  Queue([this, samples] {
    MppiConfig c = planner_->config();
    c.samples = std::clamp(samples, 2, 2000);
    Rebuild(c);
  });
}

void LiveSession::SetHorizon(int steps) {
  Queue([this, steps] {
    MppiConfig c = planner_->config();
    c.horizon = std::clamp(steps, 1, kMaxHorizon);
    c.knots = std::min(c.knots, c.horizon);
    if (c.interpolation == Interpolation::kDirect) c.knots = c.horizon;
    Rebuild(c);
  });
}

void LiveSession::Rebuild(MppiConfig c) {
  // The current sigma (maybe scaled live) carries over, per actuator.
  c.sigma = planner_->sigma();
  auto next = std::make_unique<MppiPlanner>(model_.get(), c, *task_);
  next->AdoptPlan(planner_->plan());
  planner_ = std::move(next);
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

void LiveSession::PlannerLoop() {
  Pacer pacer(1.0 / config_.planner.rate_hz);
  std::deque<Clock::time_point> recent;
  std::vector<std::function<void()>> batch;
  while (!done_) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      batch.swap(commands_);
    }
    for (auto& c : batch) c();  // between iterations: the only place planner and task change
    const long n = static_cast<long>(batch.size());
    batch.clear();
    states_->Fetch();
    const StateSample& x = states_->front();
    task_->Observe(x.qpos.data(), x.time);
    const Plan& plan = planner_->Iterate(x.qpos.data(), x.qvel.data(), x.time);
    PlanSample& out = plans_->back();
    out.plan.CopyFrom(plan);
    out.phase = task_->goals().index();
    out.goal = task_->Goal(x.qpos.data());
    plans_->Publish();
    const Clock::time_point now = Clock::now();
    recent.push_back(now);
    while (!recent.empty() && now - recent.front() > std::chrono::seconds(1)) recent.pop_front();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      snapshot_.goal = out.goal;
      snapshot_.phase = out.phase;
      snapshot_.lambda = planner_->config().lambda;
      snapshot_.sigma0 = planner_->sigma().empty() ? 0 : planner_->sigma()[0];
      snapshot_.samples = planner_->config().samples;
      snapshot_.horizon = planner_->config().horizon;
      for (std::size_t i = 0; i < snapshot_.weights.size(); ++i)
        snapshot_.weights[i] = task_->config().costs[i].weight;
      snapshot_.planning_hz = static_cast<double>(recent.size());
      snapshot_.cost_nominal = planner_->nominal_cost();
      applied_ += n;
      snapshot_.commands_applied = applied_;
    }
    if (n) applied_cv_.notify_all();
    pacer.Wait();
  }
}

void LiveSession::PlantLoop() {
  const mjModel* m = plant_.model();
  const mjData* d = plant_.data();
  const double dt = plant_.timestep();
  Clock::time_point next = Clock::now();
  long step = 0;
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
      plans_->Fetch();
      plant_.Step(plans_->front().plan);
      StateSample& x = states_->back();
      x.time = d->time;
      std::copy(d->qpos, d->qpos + m->nq, x.qpos.begin());
      std::copy(d->qvel, d->qvel + m->nv, x.qvel.begin());
      states_->Publish();
      if (++step % 5 == 0) {  // 100 Hz is plenty for drawing
        std::lock_guard<std::mutex> lock(mutex_);
        snapshot_.time = d->time;
        std::copy(d->qpos, d->qpos + m->nq, snapshot_.qpos.begin());
        std::copy(d->qvel, d->qvel + m->nv, snapshot_.qvel.begin());
      }
    }
    next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dt));
    if (Clock::now() > next + std::chrono::milliseconds(50)) next = Clock::now();  // fell behind
    std::this_thread::sleep_until(next);
  }
}

}  // namespace wbmppi
