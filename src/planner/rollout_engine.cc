#include "wbmppi/planner/rollout_engine.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "wbmppi/config/config_error.h"
#include "wbmppi/planner/noise.h"

namespace wbmppi {

namespace {

// Copies the dynamic state needed to reproduce a step exactly (warm start included).
void CopyState(const mjModel* m, const mjData* src, mjData* dst) {
  dst->time = src->time;
  mju_copy(dst->qpos, src->qpos, m->nq);
  mju_copy(dst->qvel, src->qvel, m->nv);
  mju_copy(dst->act, src->act, m->na);
  mju_copy(dst->qacc_warmstart, src->qacc_warmstart, m->nv);
  mju_copy(dst->mocap_pos, src->mocap_pos, 3 * m->nmocap);
  mju_copy(dst->mocap_quat, src->mocap_quat, 4 * m->nmocap);
  mju_zero(dst->qfrc_applied, m->nv);
  mju_zero(dst->xfrc_applied, 6 * m->nbody);
  for (int i = 0; i < mjNWARNING; ++i) dst->warning[i].number = 0;
}

// MuJoCo's own checks of a step: a bad acceleration in it, or a bad position or velocity that
// the step before left (mj_step checks qpos and qvel, NaN or beyond 1e10, before it steps).
bool Warned(const mjData* d) {
  return d->warning[mjWARN_BADQACC].number > 0 || d->warning[mjWARN_BADQPOS].number > 0 ||
         d->warning[mjWARN_BADQVEL].number > 0;
}

bool Diverged(const mjModel* m, const mjData* d) {
  if (Warned(d)) return true;
  for (int i = 0; i < m->nq; ++i)
    if (!std::isfinite(d->qpos[i])) return true;
  for (int i = 0; i < m->nv; ++i)
    if (!std::isfinite(d->qvel[i])) return true;
  return false;
}

}  // namespace

std::vector<double> KnotTimes(const MppiConfig& c) {
  const int k = c.interpolation == Interpolation::kDirect ? c.horizon : c.knots;
  std::vector<double> t(k, 0.0);
  for (int j = 0; j < k; ++j) {
    switch (c.interpolation) {
      case Interpolation::kDirect:  // one knot per step
        t[j] = j * c.dt;
        break;
      case Interpolation::kZero:  // each knot holds an equal share of the T steps
        t[j] = j * c.horizon * c.dt / k;
        break;
      case Interpolation::kLinear:  // the first knot at step 0, the last at step T-1
      case Interpolation::kCubic:
        t[j] = k == 1 ? 0.0 : j * (c.horizon - 1) * c.dt / (k - 1);
        break;
    }
  }
  return t;
}

std::vector<double> ExpandSigma(const std::vector<double>& sigma, int nu) {
  const int ns = static_cast<int>(sigma.size());
  if (ns == 0 || ns > nu || nu % ns != 0)
    throw ConfigError("planner: field 'planner.sigma' has " + std::to_string(ns) +
                      " entries; allowed " + std::to_string(nu) +
                      " (one per actuator) or a number that divides it (a pattern repeated in "
                      "actuator order)");
  std::vector<double> s(nu);
  for (int i = 0; i < nu; ++i) s[i] = sigma[i % ns];
  return s;
}

RolloutEngine::RolloutEngine(const mjModel* model, const MppiConfig& config, Task& task)
    : config_(config),
      task_(task),
      basis_(config.interpolation, KnotTimes(config)),
      pool_(config.threads) {
  if (!model) throw ConfigError("planner: no model");
  nu_ = model->nu;
  knots_ = basis_.knots();
  if (nu_ <= 0) throw ConfigError("planner: the model has no actuators");
  for (int i = 0; i < nu_; ++i)
    if (!model->actuator_ctrllimited[i])
      throw ConfigError("planner: actuator " + std::to_string(i) + " has no ctrlrange");
  sigma_ = ExpandSigma(config.sigma, nu_);
  if (config.feedforward && !task.has_reference_controls())
    throw ConfigError(
        "planner: field 'planner.feedforward' is true, but the task has no reference controls "
        "(the walk family's gait gives them when every actuator is a position servo or a motor "
        "behind robot.motor_pd; set planner.feedforward: false)");
  model_ = mj_copyModel(nullptr, model);
  model_->opt.timestep = config.dt;
  start_ = mj_makeData(model_);
  for (int w = 0; w < pool_.size(); ++w) {
    worker_data_.push_back(mj_makeData(model_));
    primed_data_.push_back(mj_makeData(model_));
  }
  primed_epoch_.assign(primed_data_.size(), 0);
  state_size_ = static_cast<std::size_t>(model_->nq + model_->nv + model_->na);
  primed_state_.assign(primed_data_.size() * state_size_, 0.0);

  const int t = config.horizon;
  step_weights_.assign(static_cast<std::size_t>(t) * knots_, 0.0);
  for (int k = 0; k < t; ++k) basis_.Weights(k * config.dt, &step_weights_[k * knots_]);
  shifted_.assign(static_cast<std::size_t>(knots_) * nu_, 0.0);
  if (config.feedforward) reference_.assign(static_cast<std::size_t>(t + 1) * nu_, 0.0);
  scratch_.assign(static_cast<std::size_t>(2) * nu_, 0.0);
  sample_knots_.assign(static_cast<std::size_t>(config.samples) * knots_ * nu_, 0.0);
  sample_ctrl_.assign(static_cast<std::size_t>(config.samples) * t * nu_, 0.0);
  costs_.assign(config.samples, 0.0);
  diverged_.assign(config.samples, 0);
  rollout_start_.assign(pool_.size(), Clock::time_point{});
  rollout_length_.assign(pool_.size(), Clock::duration::zero());
}

RolloutEngine::~RolloutEngine() {
  for (mjModel* m : variants_) mj_deleteModel(m);
  for (mjData* d : worker_data_) mj_deleteData(d);
  for (mjData* d : primed_data_) mj_deleteData(d);
  mj_deleteData(start_);
  mj_deleteModel(model_);
}

void RolloutEngine::scale_sigma(double factor) {
  for (double& s : sigma_) s *= factor;
}

const double* RolloutEngine::sample_knots(int n) const {
  return &sample_knots_[static_cast<std::size_t>(n) * knots_ * nu_];
}

const double* RolloutEngine::sample_controls(int n) const {
  return &sample_ctrl_[static_cast<std::size_t>(n) * config_.horizon * nu_];
}

void RolloutEngine::ClampKnots(double* knots) const {
  for (int j = 0; j < knots_; ++j)
    for (int i = 0; i < nu_; ++i) {
      double& u = knots[j * nu_ + i];
      const double lo = model_->actuator_ctrlrange[2 * i],
                   hi = model_->actuator_ctrlrange[2 * i + 1];
      // Offsets from a reference inside the range: no offset beyond the range's width is useful.
      u = config_.feedforward ? std::clamp(u, lo - hi, hi - lo) : std::clamp(u, lo, hi);
    }
}

void RolloutEngine::ResetKnots(const double* u, double t, Plan* plan) const {
  double* v = plan->knot_values();
  for (int j = 0; j < knots_; ++j)
    for (int i = 0; i < nu_; ++i) v[j * nu_ + i] = config_.feedforward ? 0.0 : u[i];
  ClampKnots(v);
  plan->set_start_time(t);
  if (config_.feedforward) {  // the controls u held until the first iteration's reference
    plan->ReserveFeedforward(config_.horizon + 1);
    plan->SetFeedforward(u, 1, t, config_.dt);
  }
}

void RolloutEngine::AttachReference(Plan* plan) const {
  if (config_.feedforward)
    plan->SetFeedforward(reference_.data(), config_.horizon + 1, start_->time, config_.dt);
}

void RolloutEngine::ShiftPlan(Plan* plan, double time) {
  const std::vector<double>& tau = basis_.times();
  for (int j = 0; j < knots_; ++j) plan->EvaluateSpline(time + tau[j], &shifted_[j * nu_]);
  std::copy(shifted_.begin(), shifted_.end(), plan->knot_values());
  plan->set_start_time(time);
}

void RolloutEngine::Resample(const Plan& other, Plan* plan) {
  const std::vector<double>& tau = basis_.times();
  const double t = other.start_time();
  // With a feedforward the knots are offsets from it: `other`'s own offsets if it has one (its
  // feedforward taken over), else its controls less this plan's feedforward.
  const bool take_ff = config_.feedforward && other.feedforward_rows() > 0;
  for (int j = 0; j < knots_; ++j) {
    double* k = &shifted_[j * nu_];
    if (take_ff) {
      other.EvaluateSpline(t + tau[j], k);
      continue;
    }
    other.Evaluate(t + tau[j], k);
    if (!config_.feedforward || plan->feedforward_rows() == 0) continue;
    double* full = scratch_.data();
    double* spline = full + nu_;
    plan->Evaluate(t + tau[j], full);
    plan->EvaluateSpline(t + tau[j], spline);
    for (int i = 0; i < nu_; ++i) k[i] -= full[i] - spline[i];
  }
  if (take_ff)
    plan->SetFeedforward(other.feedforward(), other.feedforward_rows(), other.feedforward_start(),
                         other.feedforward_dt());
  std::copy(shifted_.begin(), shifted_.end(), plan->knot_values());
  ClampKnots(plan->knot_values());
  plan->set_start_time(t);
}

void RolloutEngine::Begin(const double* qpos, const double* qvel, double time, const Plan& plan) {
  start_->time = time;
  mju_copy(start_->qpos, qpos, model_->nq);
  mju_copy(start_->qvel, qvel, model_->nv);
  plan.Evaluate(time, start_->ctrl);
  for (int i = 0; i < mjNWARNING; ++i) start_->warning[i].number = 0;
  mj_forward(model_, start_);
  // Every rollout warm-starts its solver from the start state's own acceleration: no hidden state
  // carries over from earlier iterations.
  mju_copy(start_->qacc_warmstart, start_->qacc, model_->nv);
  ++epoch_;  // every primed data is stale now
  not_run_ = planned_ = 0;
  task_.BeginIteration(model_, start_, time, config_.horizon, config_.dt);
  if (config_.feedforward)
    for (int k = 0; k <= config_.horizon; ++k) task_.ReferenceControl(k, &reference_[k * nu_]);
}

void RolloutEngine::SetRolloutModels(const std::vector<const mjModel*>& models) {
  for (mjModel* m : variants_) mj_deleteModel(m);
  variants_.clear();
  for (const mjModel* m : models) {
    if (!m || m->nq != model_->nq || m->nv != model_->nv || m->nu != model_->nu ||
        m->nbody != model_->nbody || m->ngeom != model_->ngeom || m->nsensor != model_->nsensor)
      throw ConfigError("planner.robust: a rollout model's structure differs from the planner's");
    mjModel* c = mj_copyModel(nullptr, m);
    c->opt.timestep = config_.dt;
    variants_.push_back(c);
  }
  for (mjData* d : primed_data_) mj_deleteData(d);
  primed_data_.clear();
  for (int w = 0; w < pool_.size(); ++w)
    for (int j = 0; j < rollout_models(); ++j)
      primed_data_.push_back(mj_makeData(variants_.empty() ? model_ : variants_[j]));
  primed_epoch_.assign(primed_data_.size(), 0);
  state_size_ = static_cast<std::size_t>(model_->nq + model_->nv + model_->na);
  primed_state_.assign(primed_data_.size() * state_size_, 0.0);
  const std::size_t cells = static_cast<std::size_t>(config_.samples) * variants_.size();
  model_costs_.assign(cells, 0.0);
  model_diverged_.assign(cells, 0);
  aggregate_scratch_.assign(variants_.size(), 0.0);
}

void RolloutEngine::Rollouts(const double* nominal, std::uint64_t iteration,
                             const double* noise_std) {
  if (variants_.empty()) {  // the nominal model alone: one pass per sample
    auto body = [this, nominal, iteration, noise_std](int worker, int n) {
      if (SkipForDeadline(worker, n, &costs_[n], &diverged_[n])) return;
      MakeSample(n, nominal, iteration, noise_std);
      Simulate(worker, n, -1, &costs_[n], &diverged_[n]);
      RolloutDone(worker);
    };
    pool_.ParallelFor(config_.samples, body);
    CountNotRun(diverged_);
    return;
  }
  auto make = [this, nominal, iteration, noise_std](int, int n) {
    MakeSample(n, nominal, iteration, noise_std);
  };
  pool_.ParallelFor(config_.samples, make);
  const int models = static_cast<int>(variants_.size());
  if (config_.robust.mode == RobustMode::kSpread) {
    auto run = [this, models](int worker, int n) {
      if (SkipForDeadline(worker, n, &costs_[n], &diverged_[n])) return;
      Simulate(worker, n, n % models, &costs_[n], &diverged_[n]);
      RolloutDone(worker);
    };
    pool_.ParallelFor(config_.samples, run);
    CountNotRun(diverged_);
    return;
  }
  auto run = [this, models](int worker, int i) {
    if (SkipForDeadline(worker, i / models, &model_costs_[i], &model_diverged_[i])) return;
    Simulate(worker, i / models, i % models, &model_costs_[i], &model_diverged_[i]);
    RolloutDone(worker);
  };
  pool_.ParallelFor(config_.samples * models, run);
  CountNotRun(model_diverged_);
  Aggregate();
}

bool RolloutEngine::SkipForDeadline(int worker, int n, double* cost, char* flag) {
  if (deadline_ == Clock::time_point::max()) return false;
  const Clock::time_point now = Clock::now();
  if (n > 0 && now + rollout_length_[worker] > deadline_) {
    *cost = config_.divergence_cost;
    *flag = kNotRun;
    return true;
  }
  rollout_start_[worker] = now;
  return false;
}

void RolloutEngine::RolloutDone(int worker) {
  if (deadline_ == Clock::time_point::max()) return;
  rollout_length_[worker] = Clock::now() - rollout_start_[worker];
}

void RolloutEngine::CountNotRun(const std::vector<char>& flags) {
  planned_ += static_cast<int>(flags.size());
  for (char f : flags) not_run_ += f == kNotRun;
}

void RolloutEngine::Aggregate() {
  const int models = static_cast<int>(variants_.size());
  const RobustConfig& r = config_.robust;
  for (int n = 0; n < config_.samples; ++n) {
    const double* c = &model_costs_[static_cast<std::size_t>(n) * models];
    const char* bad = &model_diverged_[static_cast<std::size_t>(n) * models];
    diverged_[n] = 0;
    for (int m = 0; m < models; ++m) diverged_[n] |= bad[m];
    if (diverged_[n]) {
      costs_[n] = config_.divergence_cost;
      continue;
    }
    double out = 0;
    switch (r.aggregate) {
      case RobustAggregate::kMean:
        for (int m = 0; m < models; ++m) out += c[m];
        out /= models;
        break;
      case RobustAggregate::kWorst:
        out = *std::max_element(c, c + models);
        break;
      case RobustAggregate::kCvar: {  // mean of the worst ceil(alpha M)
        const int k =
            std::clamp(static_cast<int>(std::ceil(r.cvar_alpha * models - 1e-9)), 1, models);
        std::copy(c, c + models, aggregate_scratch_.begin());
        std::partial_sort(aggregate_scratch_.begin(), aggregate_scratch_.begin() + k,
                          aggregate_scratch_.end(), std::greater<double>());
        for (int m = 0; m < k; ++m) out += aggregate_scratch_[m];
        out /= k;
        break;
      }
    }
    costs_[n] = out;
  }
}

void RolloutEngine::MakeSample(int n, const double* nominal, std::uint64_t iteration,
                               const double* noise_std) {
  const int t = config_.horizon;
  double* knots = &sample_knots_[static_cast<std::size_t>(n) * knots_ * nu_];
  NoiseStream noise(config_.seed, iteration, static_cast<std::uint64_t>(n));
  for (int j = 0; j < knots_; ++j)
    for (int i = 0; i < nu_; ++i) {
      const double sd = noise_std ? noise_std[j * nu_ + i] : sigma_[i];
      knots[j * nu_ + i] = nominal[j * nu_ + i] + (n == 0 ? 0.0 : sd * noise.Normal());
    }
  ClampKnots(knots);

  double* ctrl = &sample_ctrl_[static_cast<std::size_t>(n) * t * nu_];
  for (int k = 0; k < t; ++k) {
    double* u = ctrl + k * nu_;
    const double* w = &step_weights_[k * knots_];
    if (config_.feedforward)
      std::copy(&reference_[k * nu_], &reference_[(k + 1) * nu_], u);
    else
      std::fill(u, u + nu_, 0.0);
    for (int j = 0; j < knots_; ++j)
      if (w[j] != 0)
        for (int i = 0; i < nu_; ++i) u[i] += w[j] * knots[j * nu_ + i];
    for (int i = 0; i < nu_; ++i)
      u[i] = std::clamp(u[i], model_->actuator_ctrlrange[2 * i],
                        model_->actuator_ctrlrange[2 * i + 1]);
  }
}

const mjData* RolloutEngine::SharedFirstStep(int worker, int model, const mjModel* m,
                                             const double* ctrl) {
  const std::size_t slot = static_cast<std::size_t>(worker) * rollout_models() +
                           static_cast<std::size_t>(std::max(model, 0));
  mjData* p = primed_data_[slot];
  if (primed_epoch_[slot] != epoch_) {
    // The position and velocity stages of the start state (they do not depend on ctrl).
    CopyState(m, start_, p);
    mj_step1(m, p);
    if (p->warning[mjWARN_BADQPOS].number > 0 || p->warning[mjWARN_BADQVEL].number > 0)
      return nullptr;  // MuJoCo reset p: step from scratch, which flags the divergence
    // The state as mj_step1 left it: it normalises quaternions in qpos in place, so this is
    // the state mj_step would integrate from (the start state's bits may differ in the last
    // place).
    double* saved = &primed_state_[slot * state_size_];
    mju_copy(saved, p->qpos, m->nq);
    mju_copy(saved + m->nq, p->qvel, m->nv);
    mju_copy(saved + m->nq + m->nv, p->act, m->na);
    primed_epoch_[slot] = epoch_;
  } else {
    // mj_step2 only integrated the state and wrote its own outputs: put the state back.
    const double* saved = &primed_state_[slot * state_size_];
    p->time = start_->time;
    mju_copy(p->qpos, saved, m->nq);
    mju_copy(p->qvel, saved + m->nq, m->nv);
    mju_copy(p->act, saved + m->nq + m->nv, m->na);
    mju_copy(p->qacc_warmstart, start_->qacc_warmstart, m->nv);
    for (int i = 0; i < mjNWARNING; ++i) p->warning[i].number = 0;
  }
  mju_copy(p->ctrl, ctrl, nu_);
  mj_step2(m, p);
  // A bad acceleration made MuJoCo reset p: prime it again for the next rollout.
  if (p->warning[mjWARN_BADQACC].number > 0) primed_epoch_[slot] = 0;
  return p;
}

void RolloutEngine::Simulate(int worker, int n, int model, double* cost_out, char* diverged) {
  const mjModel* m = model < 0 ? model_ : variants_[model];
  const int t = config_.horizon;
  const double* ctrl = &sample_ctrl_[static_cast<std::size_t>(n) * t * nu_];
  mjData* d = worker_data_[worker];
  double cost = 0;
  *diverged = 0;
  int k = 0;
  const mjData* p =
      config_.share_first_step && t > 0 ? SharedFirstStep(worker, model, m, ctrl) : nullptr;
  // Root paths (RecordRootPaths): in robust mode each, the first model's rollout of a sample.
  const bool record = path_stride_ > 0 && (config_.robust.mode != RobustMode::kEach || model <= 0);
  int point = 0;  // the last recorded point
  if (record) RecordPoint(n, 0, start_);
  if (p) {
    // Step 1 ran on the primed data, which now holds exactly what mj_step on d would have left.
    if (Diverged(m, p)) {
      *diverged = 1;
    } else {
      cost += task_.StageCost(m, p, 1);
      CopyState(m, p, d);
      k = 1;
      if (record && path_stride_ == 1) RecordPoint(n, point = 1, d);
    }
  } else {
    CopyState(m, start_, d);
  }
  for (; k < t && !*diverged; ++k) {
    mju_copy(d->ctrl, ctrl + k * nu_, nu_);
    mj_step(m, d);
    // A non-finite state after step k < T makes step k + 1 raise MuJoCo's warning, so the state
    // itself is scanned only after the last step: the same rollouts are flagged either way.
    if (k + 1 < t ? Warned(d) : Diverged(m, d)) {
      *diverged = 1;
      break;
    }
    cost += task_.StageCost(m, d, k + 1);
    if (record && (k + 1) % path_stride_ == 0) RecordPoint(n, point = (k + 1) / path_stride_, d);
  }
  // A diverged rollout: its last recorded point to the end.
  if (record && *diverged) {
    double* path = &paths_[static_cast<std::size_t>(n) * path_points_ * 3];
    for (int i = point + 1; i < path_points_; ++i) mju_copy3(path + 3 * i, path + 3 * point);
  }
  if (*diverged || !std::isfinite(cost)) {
    *diverged = 1;
    cost = config_.divergence_cost;
  }
  *cost_out = cost;
}

void RolloutEngine::RecordRootPaths(int stride) {
  if (stride < 1) throw ConfigError("planner: root path stride " + std::to_string(stride) + " < 1");
  root_qpos_ = -1;
  for (int j = 0; j < model_->njnt && root_qpos_ < 0; ++j)
    if (model_->jnt_type[j] == mjJNT_FREE) root_qpos_ = model_->jnt_qposadr[j];
  if (root_qpos_ < 0)
    throw ConfigError("planner: root paths need a free joint; the planner model has none");
  path_stride_ = stride;
  path_points_ = 1 + config_.horizon / stride;
  paths_.assign(static_cast<std::size_t>(config_.samples) * path_points_ * 3, 0.0);
}

RootPaths RolloutEngine::root_paths() const {
  RootPaths r;
  if (path_stride_ == 0) return r;
  r.samples = config_.samples;
  r.points = path_points_;
  r.stride = path_stride_;
  r.dt = config_.dt;
  r.xyz = paths_.data();
  return r;
}

void RolloutEngine::RecordPoint(int n, int index, const mjData* d) {
  if (index >= path_points_) return;
  mju_copy3(&paths_[(static_cast<std::size_t>(n) * path_points_ + index) * 3],
            d->qpos + root_qpos_);
}

}  // namespace wbmppi
