#include "wbmppi/planner/mppi_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "wbmppi/config/config_error.h"
#include "wbmppi/planner/noise.h"

namespace wbmppi {

namespace {

void SilentWarning(const char*) {}

std::vector<double> KnotTimes(const MppiConfig& c) {
  const bool direct = c.interpolation == Interpolation::kDirect;
  const int k = direct ? c.horizon : c.knots;
  std::vector<double> t(k, 0.0);
  for (int j = 0; j < k; ++j)
    t[j] = direct ? j * c.dt : (k == 1 ? 0.0 : j * (c.horizon - 1) * c.dt / (k - 1));
  return t;
}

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

bool Diverged(const mjModel* m, const mjData* d) {
  if (d->warning[mjWARN_BADQACC].number > 0 || d->warning[mjWARN_BADQPOS].number > 0 ||
      d->warning[mjWARN_BADQVEL].number > 0)
    return true;
  for (int i = 0; i < m->nq; ++i)
    if (!std::isfinite(d->qpos[i])) return true;
  for (int i = 0; i < m->nv; ++i)
    if (!std::isfinite(d->qvel[i])) return true;
  return false;
}

}  // namespace

MppiPlanner::MppiPlanner(const mjModel* model, const MppiConfig& config, Task& task)
    : config_(config),
      task_(task),
      basis_(config.interpolation, KnotTimes(config)),
      pool_(config.threads),
      plan_(basis_, model ? model->nu : 0) {
  if (!model) throw ConfigError("planner: no model");
  // Divergence is detected from mjData warning counters; the default handler would print and write
  // MUJOCO_LOG.TXT from inside rollouts.
  mju_user_warning = SilentWarning;
  nu_ = model->nu;
  knots_ = basis_.knots();
  if (nu_ <= 0) throw ConfigError("planner: the model has no actuators");
  for (int i = 0; i < nu_; ++i)
    if (!model->actuator_ctrllimited[i])
      throw ConfigError("planner: actuator " + std::to_string(i) + " has no ctrlrange");
  const int ns = static_cast<int>(config.sigma.size());
  if (ns == nu_) {
    sigma_ = config.sigma;
  } else if (ns == 3 && nu_ % 3 == 0) {
    for (int i = 0; i < nu_; ++i) sigma_.push_back(config.sigma[i % 3]);
  } else {
    throw ConfigError("planner: field 'planner.sigma' has " + std::to_string(ns) +
                      " entries; allowed 3 (hip, thigh, calf) or " + std::to_string(nu_) +
                      " (one per actuator)");
  }
  model_ = mj_copyModel(nullptr, model);
  model_->opt.timestep = config.dt;
  start_ = mj_makeData(model_);
  for (int w = 0; w < pool_.size(); ++w) worker_data_.push_back(mj_makeData(model_));

  const int t = config.horizon;
  step_weights_.assign(static_cast<std::size_t>(t) * knots_, 0.0);
  for (int k = 0; k < t; ++k) basis_.Weights(k * config.dt, &step_weights_[k * knots_]);
  shifted_.assign(static_cast<std::size_t>(knots_) * nu_, 0.0);
  sample_knots_.assign(static_cast<std::size_t>(config.samples) * knots_ * nu_, 0.0);
  sample_ctrl_.assign(static_cast<std::size_t>(config.samples) * t * nu_, 0.0);
  costs_.assign(config.samples, 0.0);
  weights_.assign(config.samples, 0.0);
  diverged_.assign(config.samples, 0);

  std::vector<double> mid(nu_);
  for (int i = 0; i < nu_; ++i)
    mid[i] = 0.5 * (model_->actuator_ctrlrange[2 * i] + model_->actuator_ctrlrange[2 * i + 1]);
  ResetPlan(mid.data(), 0.0);
}

MppiPlanner::~MppiPlanner() {
  for (mjData* d : worker_data_) mj_deleteData(d);
  mj_deleteData(start_);
  mj_deleteModel(model_);
}

void MppiPlanner::ResetPlan(const double* u, double t) {
  double* v = plan_.knot_values();
  for (int j = 0; j < knots_; ++j) std::copy(u, u + nu_, v + j * nu_);
  ClampKnots(v);
  plan_.set_start_time(t);
}

void MppiPlanner::set_lambda(double lambda) {
  if (lambda > 0) config_.lambda = lambda;
}

void MppiPlanner::scale_sigma(double factor) {
  if (!(factor > 0)) return;
  for (double& s : sigma_) s *= factor;
}

void MppiPlanner::AdoptPlan(const Plan& other) {
  const std::vector<double>& tau = basis_.times();
  const double t = other.start_time();
  for (int j = 0; j < knots_; ++j) other.Evaluate(t + tau[j], &shifted_[j * nu_]);
  std::copy(shifted_.begin(), shifted_.end(), plan_.knot_values());
  ClampKnots(plan_.knot_values());
  plan_.set_start_time(t);
}

const double* MppiPlanner::sample_knots(int n) const {
  return &sample_knots_[static_cast<std::size_t>(n) * knots_ * nu_];
}

const double* MppiPlanner::sample_controls(int n) const {
  return &sample_ctrl_[static_cast<std::size_t>(n) * config_.horizon * nu_];
}

double MppiPlanner::best_cost() const { return *std::min_element(costs_.begin(), costs_.end()); }

void MppiPlanner::ClampKnots(double* knots) const {
  for (int j = 0; j < knots_; ++j)
    for (int i = 0; i < nu_; ++i) {
      double& u = knots[j * nu_ + i];
      u = std::clamp(u, model_->actuator_ctrlrange[2 * i], model_->actuator_ctrlrange[2 * i + 1]);
    }
}

void MppiPlanner::WarmStart(double time) {
  const std::vector<double>& tau = basis_.times();
  for (int j = 0; j < knots_; ++j) plan_.Evaluate(time + tau[j], &shifted_[j * nu_]);
  std::copy(shifted_.begin(), shifted_.end(), plan_.knot_values());
  plan_.set_start_time(time);
}

bool MppiPlanner::ComputeWeights(const double* costs, const char* excluded, int n, double lambda,
                                 Weighting weighting, double* weights) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (int i = 0; i < n; ++i) {
    weights[i] = 0;
    if (excluded && excluded[i]) continue;
    lo = std::min(lo, costs[i]);
    hi = std::max(hi, costs[i]);
  }
  if (!(lo <= hi)) return false;
  double scale = lambda;
  if (weighting == Weighting::kNormalized) scale = lambda * (hi > lo ? hi - lo : 1.0);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    if (excluded && excluded[i]) continue;
    weights[i] = std::exp(-(costs[i] - lo) / scale);
    sum += weights[i];
  }
  for (int i = 0; i < n; ++i) weights[i] /= sum;  // sum >= 1: the best sample has weight exp(0)
  return true;
}

void MppiPlanner::RolloutSample(int worker, int n) {
  const int t = config_.horizon;
  double* knots = &sample_knots_[static_cast<std::size_t>(n) * knots_ * nu_];
  const double* nominal = plan_.knot_values();
  NoiseStream noise(config_.seed, iteration_, static_cast<std::uint64_t>(n));
  for (int j = 0; j < knots_; ++j)
    for (int i = 0; i < nu_; ++i)
      knots[j * nu_ + i] = nominal[j * nu_ + i] + (n == 0 ? 0.0 : sigma_[i] * noise.Normal());
  ClampKnots(knots);

  double* ctrl = &sample_ctrl_[static_cast<std::size_t>(n) * t * nu_];
  for (int k = 0; k < t; ++k) {
    double* u = ctrl + k * nu_;
    const double* w = &step_weights_[k * knots_];
    std::fill(u, u + nu_, 0.0);
    for (int j = 0; j < knots_; ++j)
      if (w[j] != 0)
        for (int i = 0; i < nu_; ++i) u[i] += w[j] * knots[j * nu_ + i];
    for (int i = 0; i < nu_; ++i)
      u[i] = std::clamp(u[i], model_->actuator_ctrlrange[2 * i],
                        model_->actuator_ctrlrange[2 * i + 1]);
  }

  mjData* d = worker_data_[worker];
  CopyState(model_, start_, d);
  double cost = 0;
  diverged_[n] = 0;
  for (int k = 0; k < t; ++k) {
    mju_copy(d->ctrl, ctrl + k * nu_, nu_);
    mj_step(model_, d);
    if (Diverged(model_, d)) {
      diverged_[n] = 1;
      break;
    }
    cost += task_.StageCost(model_, d, k + 1);
  }
  if (diverged_[n] || !std::isfinite(cost)) {
    diverged_[n] = 1;
    cost = config_.divergence_cost;
  }
  costs_[n] = cost;
}

const Plan& MppiPlanner::Iterate(const double* qpos, const double* qvel, double time) {
  WarmStart(time);
  start_->time = time;
  mju_copy(start_->qpos, qpos, model_->nq);
  mju_copy(start_->qvel, qvel, model_->nv);
  plan_.Evaluate(time, start_->ctrl);
  for (int i = 0; i < mjNWARNING; ++i) start_->warning[i].number = 0;
  mj_forward(model_, start_);
  // Every rollout warm-starts its solver from the start state's own acceleration: no hidden state
  // carries over from earlier iterations.
  mju_copy(start_->qacc_warmstart, start_->qacc, model_->nv);
  task_.BeginIteration(model_, start_, time, config_.horizon, config_.dt);

  auto body = [this](int worker, int n) { RolloutSample(worker, n); };
  pool_.ParallelFor(config_.samples, body);

  const bool any = ComputeWeights(costs_.data(), diverged_.data(), config_.samples, config_.lambda,
                                  config_.weighting, weights_.data());
  if (any) {
    double* v = plan_.knot_values();
    std::fill(v, v + knots_ * nu_, 0.0);
    for (int n = 0; n < config_.samples; ++n) {
      if (weights_[n] == 0) continue;
      const double* k = sample_knots(n);
      for (int i = 0; i < knots_ * nu_; ++i) v[i] += weights_[n] * k[i];
    }
    ClampKnots(v);
  }
  ++iteration_;
  return plan_;
}

}  // namespace wbmppi
