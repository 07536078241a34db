#include "wbmppi/identify/model_identifier.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "wbmppi/config/config_error.h"
#include "wbmppi/planner/thread_pool.h"
#include "wbmppi/plant/perturbation.h"

namespace wbmppi {

namespace {

constexpr int P = kIdentifiedParameters;
constexpr int kFriction = static_cast<int>(IdentifiedParameter::kFloorFriction);
constexpr int kDelay = static_cast<int>(IdentifiedParameter::kDelay);
using Matrix = Eigen::Matrix<double, P, P, Eigen::RowMajor>;
using Vector = Eigen::Matrix<double, P, 1>;
// The parameters before the payload's position. Without it the fit solves over these only, in
// fixed-size 4 x 4 arithmetic: the same numbers to the last bit as before it existed.
constexpr int kLeading = static_cast<int>(IdentifiedParameter::kPayloadX);

// The leading n x n block of the row-major P x P `info` as a plain matrix.
template <int N>
Eigen::Matrix<double, N, N, Eigen::RowMajor> Leading(const double* info) {
  return Eigen::Map<const Eigen::Matrix<double, N, N, Eigen::RowMajor>, 0, Eigen::OuterStride<P>>(
      info);
}

// info^-1 vec over the first N parameters, into out (the rest untouched).
template <int N>
void SolveLeading(const double* info, const double* vec, double* out) {
  const Eigen::Matrix<double, N, 1> b = Eigen::Map<const Eigen::Matrix<double, N, 1>>(vec);
  const Eigen::Matrix<double, N, 1> x = Leading<N>(info).ldlt().solve(b);
  for (int p = 0; p < N; ++p) out[p] = x[p];
}

// The diagonal of info^-1 over the first N parameters, into out (the rest untouched).
template <int N>
void VarianceLeading(const double* info, double* out) {
  const Eigen::Matrix<double, N, N, Eigen::RowMajor> covariance = Leading<N>(info).inverse();
  for (int p = 0; p < N; ++p) out[p] = covariance(p, p);
}

}  // namespace

ModelIdentifier::ModelIdentifier(const mjModel* model, int root_body, const IdentifyConfig& config,
                                 const double* initial_ctrl, bool reads_estimate)
    : config_(config), nq_(model->nq), nv_(model->nv), nu_(model->nu), dt_(model->opt.timestep) {
  bool any = false;
  for (int p = 0; p < P; ++p) {
    active_[p] = config.Estimates(p);
    any = any || active_[p];
    lo_[p] = config.Range(p)[0];
    hi_[p] = config.Range(p)[1];
    estimate_.estimated[p] = active_[p];
  }
  if (!any)
    throw ConfigError(
        "section 'identify': enabled, but no parameter is estimated (payload, kp_scale, "
        "floor_friction and actuation_delay are all false)");
  if (nu_ == 0) throw ConfigError("section 'identify': the model has no actuators");
  // The nominal model: no payload, its own gains, its floor's friction, no delay.
  nominal_[0] = 0;
  nominal_[1] = 1;
  nominal_[kFriction] = -1;
  for (int g = 0; g < model->ngeom; ++g)
    if (IsGroundGeom(model, g)) {
      nominal_[kFriction] = model->geom_friction[3 * g];
      break;
    }
  nominal_[kDelay] = 0;
  fits_position_ = active_[kLeading] || active_[kLeading + 1];
  nominal_[static_cast<int>(IdentifiedParameter::kPayloadX)] = config.payload_offset[0];
  nominal_[static_cast<int>(IdentifiedParameter::kPayloadY)] = config.payload_offset[1];
  writer_ = std::make_unique<ParameterWriter>(model, root_body, config);
  for (int p = 0; p < P; ++p) {
    theta_[p] = active_[p] ? std::clamp(nominal_[p], lo_[p], hi_[p]) : nominal_[p];
    const double range = hi_[p] - lo_[p];
    estimate_.prior_std[p] = active_[p] ? range / std::sqrt(12.0) : 0;
    // A weak prior (identify.prior_weight of the range's): it keeps the fit defined before the
    // motion reveals a parameter, and biases it little after.
    prior_information_[p] = active_[p] ? config.prior_weight * 12.0 / (range * range) : 1.0;
    prior_mean_[p] = theta_[p];
    information_[P * p + p] = prior_information_[p];
    information_vector_[p] = prior_information_[p] * prior_mean_[p];
  }
  const int root_joint = root_body >= 0 ? model->body_jntadr[root_body] : -1;
  if (reads_estimate && root_joint >= 0 && model->jnt_type[root_joint] == mjJNT_FREE) {
    root_qpos_ = model->jnt_qposadr[root_joint];
    root_dof_ = model->jnt_dofadr[root_joint];
    const double stds[kNuisance] = {
        config.estimate_height_std_m,     config.estimate_tilt_std_rad,
        config.estimate_tilt_std_rad,     config.estimate_velocity_std_mps,
        config.estimate_velocity_std_mps, config.estimate_velocity_std_mps};
    for (int i = 0; i < kNuisance; ++i) {
      nuisance_std_[i] = stds[i];
      nuisance_ = nuisance_ || stds[i] > 0;
    }
  }
  const int slots = 1 + P + (nuisance_ ? kNuisance : 0);
  for (int i = 0; i < slots; ++i) {
    models_.emplace_back(mj_copyModel(nullptr, model));
    data_.emplace_back(mj_makeData(models_.back().get()));
  }
  if (nuisance_) {
    nuisance_predicted_.resize(static_cast<std::size_t>(kNuisance) * nv_);
    nuisance_qpos_.resize(static_cast<std::size_t>(kNuisance) * nq_);
    nuisance_qvel_.resize(static_cast<std::size_t>(kNuisance) * nv_);
  }
  predicted_.resize(static_cast<std::size_t>(1 + P) * nv_);
  start_qpos_.resize(nq_);
  start_qvel_.resize(nv_);
  end_qvel_.resize(nv_);
  const int max_delay = active_[kDelay] ? static_cast<int>(std::ceil(hi_[kDelay] / dt_ - 1e-9)) : 0;
  ring_ = config.window_steps + max_delay + 2;
  commands_.resize(static_cast<std::size_t>(ring_ + 1) * nu_);
  for (int k = 0; k <= ring_; ++k) std::copy(initial_ctrl, initial_ctrl + nu_, &commands_[k * nu_]);
  if (config.threads > 1) pool_ = std::make_unique<ThreadPool>(config.threads);
  UpdateEstimate();
}

ModelIdentifier::~ModelIdentifier() = default;

void ModelIdentifier::Reset(const double* qpos, const double* qvel, double time) {
  std::copy(qpos, qpos + nq_, start_qpos_.begin());
  std::copy(qvel, qvel + nv_, start_qvel_.begin());
  start_time_ = time;
  window_start_ = step_count_;
}

bool ModelIdentifier::Step(const double* sent_ctrl, const double* qpos, const double* qvel,
                           double time) {
  std::copy(sent_ctrl, sent_ctrl + nu_, &commands_[(step_count_ % ring_) * nu_]);
  ++step_count_;
  if (step_count_ - window_start_ < config_.window_steps) return false;
  std::copy(qvel, qvel + nv_, end_qvel_.begin());
  Fit();
  ++estimate_.windows;
  UpdateEstimate();
  Reset(qpos, qvel, time);
  return estimate_.windows % config_.update_windows == 0;
}

void ModelIdentifier::PerturbStart(int i) {
  double* q = &nuisance_qpos_[static_cast<std::size_t>(i) * nq_];
  double* v = &nuisance_qvel_[static_cast<std::size_t>(i) * nv_];
  std::copy(start_qpos_.begin(), start_qpos_.end(), q);
  std::copy(start_qvel_.begin(), start_qvel_.end(), v);
  const double h = nuisance_std_[i];
  if (i == 0) {
    q[root_qpos_ + 2] += h;
  } else if (i <= 2) {  // a rotation about the world's x (roll) or y (pitch) axis
    const double axis[3] = {i == 1 ? 1.0 : 0.0, i == 2 ? 1.0 : 0.0, 0.0};
    double turn[4], turned[4];
    mju_axisAngle2Quat(turn, axis, h);
    mju_mulQuat(turned, turn, q + root_qpos_ + 3);
    mju_copy4(q + root_qpos_ + 3, turned);
  } else {  // a free joint's linear velocity is in the world frame
    v[root_dof_ + i - 3] += h;
  }
}

void ModelIdentifier::Predict(int slot, double delay, const double* qpos, const double* qvel,
                              double* qvel_out) {
  const mjModel* m = models_[slot].get();
  mjData* d = data_[slot].get();
  std::copy(qpos, qpos + nq_, d->qpos);
  std::copy(qvel, qvel + nv_, d->qvel);
  mju_zero(d->act, m->na);
  d->time = start_time_;
  // The delay in plant steps, fractional: between sent commands a Catmull-Rom spline, which
  // passes through them and has a continuous slope there, so that the finite difference of the
  // delay is the prediction's derivative also at whole steps (a line between them has a kink at
  // every step, where a plant's whole-step delay sits).
  const double lag = delay / dt_;
  const long newest = window_start_ + config_.window_steps - 1;  // the last command sent
  auto sent = [&](long k) {
    k = std::min(k, newest);
    return k < 0 ? &commands_[ring_ * nu_] : &commands_[(k % ring_) * nu_];
  };
  for (int s = 0; s < config_.window_steps; ++s) {
    double f = static_cast<double>(window_start_ + s) - lag;  // the sent step acting now
    if (std::abs(f - std::round(f)) < 1e-6) f = std::round(f);
    const long k = static_cast<long>(std::floor(f));
    const double w = f - static_cast<double>(k);
    if (w == 0) {
      const double* a = sent(k);
      std::copy(a, a + nu_, d->ctrl);
    } else {
      const double *a = sent(k - 1), *b = sent(k), *c = sent(k + 1), *e = sent(k + 2);
      const double w2 = w * w, w3 = w2 * w;
      for (int i = 0; i < nu_; ++i)
        d->ctrl[i] =
            0.5 * (2 * b[i] + (c[i] - a[i]) * w + (2 * a[i] - 5 * b[i] + 4 * c[i] - e[i]) * w2 +
                   (3 * b[i] - a[i] - 3 * c[i] + e[i]) * w3);
    }
    mj_step(m, d);
  }
  std::copy(d->qvel, d->qvel + nv_, qvel_out);
}

void ModelIdentifier::Fit() {
  // The estimate and each active parameter nudged by `difference` of its range (backwards at
  // the range's top).
  for (int i = 0; i <= P; ++i) std::copy(theta_, theta_ + P, nudged_[i]);
  for (int p = 0; p < P; ++p) {
    if (!active_[p]) continue;
    double h = config_.difference * (hi_[p] - lo_[p]);
    if (theta_[p] + h > hi_[p]) h = -h;
    step_[p] = h;
    nudged_[1 + p][p] += h;
  }
  auto body = [this](int, int i) {
    if (i > P) {  // start-state error i - 1 - P at the estimate
      const int n = i - 1 - P;
      if (nuisance_std_[n] <= 0) return;
      writer_->Write(models_[i].get(), data_[i].get(), theta_, active_);
      PerturbStart(n);
      Predict(i, active_[kDelay] ? theta_[kDelay] : 0.0, &nuisance_qpos_[n * nq_],
              &nuisance_qvel_[n * nv_], &nuisance_predicted_[n * nv_]);
      return;
    }
    if (i > 0 && !active_[i - 1]) return;
    writer_->Write(models_[i].get(), data_[i].get(), nudged_[i], active_);
    Predict(i, active_[kDelay] ? nudged_[i][kDelay] : 0.0, start_qpos_.data(), start_qvel_.data(),
            &predicted_[i * nv_]);
  };
  const int slots = static_cast<int>(models_.size());
  if (pool_)
    pool_->ParallelFor(slots, body);
  else
    for (int i = 0; i < slots; ++i) body(0, i);

  // Recursive least squares of the window's linearised measurement z = y - h(t) + J t = J theta
  // (y the measured velocities, h(t) the prediction at the estimate t, J its finite differences):
  // A <- l (A - A0) + A0 + J'J / s^2, b <- l (b - A0 t0) + A0 t0 + J'z / s^2, target A^-1 b,
  // where the prior A0, t0 (the nominal values) is never forgotten.
  const double inv_var = 1.0 / (config_.velocity_noise * config_.velocity_noise);
  Matrix jtj = Matrix::Zero();
  Vector jtz = Vector::Zero();
  const double* v0 = &predicted_[0];
  bool finite = true;
  // Errors in variables: the window's velocities also depend on the start state's errors x
  // (root height, tilt, velocity; prior N(0, D), D their stds squared), with sensitivities Jx.
  // Marginalising x out, the window's information about theta is J' W J with
  // W = (s^2 I + Jx D Jx')^-1 = (I - Jx M^-1 Jx') / s^2, M = s^2 D^-1 + Jx'Jx (Woodbury).
  using Nuisance = Eigen::Matrix<double, kNuisance, 1>;
  Eigen::Matrix<double, P, kNuisance> jtx = Eigen::Matrix<double, P, kNuisance>::Zero();
  Eigen::Matrix<double, kNuisance, kNuisance> xtx =
      Eigen::Matrix<double, kNuisance, kNuisance>::Zero();
  Nuisance xtz = Nuisance::Zero();
  for (int j = 0; j < nv_; ++j) {
    double xcol[kNuisance] = {};
    for (int n = 0; nuisance_ && n < kNuisance; ++n)
      if (nuisance_std_[n] > 0)
        xcol[n] = nuisance_predicted_[n * nv_ + j] - v0[j];  // an error of one std
    double col[P] = {};
    double z = end_qvel_[j] - v0[j];
    for (int p = 0; p < P; ++p) {
      if (!active_[p]) continue;
      col[p] = (predicted_[(1 + p) * nv_ + j] - v0[j]) / step_[p];
      z += col[p] * theta_[p];
    }
    finite = finite && std::isfinite(z);
    for (int p = 0; p < P; ++p) {
      finite = finite && std::isfinite(col[p]);
      jtz[p] += col[p] * z;
      for (int q = 0; q < P; ++q) jtj(p, q) += col[p] * col[q];
    }
    if (!nuisance_) continue;
    for (int n = 0; n < kNuisance; ++n) {
      finite = finite && std::isfinite(xcol[n]);
      xtz[n] += xcol[n] * z;
      for (int p = 0; p < P; ++p) jtx(p, n) += col[p] * xcol[n];
      for (int m = 0; m < kNuisance; ++m) xtx(n, m) += xcol[n] * xcol[m];
    }
  }
  if (nuisance_ && finite) {
    // xcol is per std of its error, so D is the identity in these units; an error left out
    // (std 0) has a zero column and a unit diagonal, and drops out.
    const double var = config_.velocity_noise * config_.velocity_noise;
    Eigen::Matrix<double, kNuisance, kNuisance> m = xtx;
    for (int n = 0; n < kNuisance; ++n) m(n, n) += nuisance_std_[n] > 0 ? var : 1.0;
    const Eigen::LDLT<Eigen::Matrix<double, kNuisance, kNuisance>> ldlt(m);
    jtj -= jtx * ldlt.solve(jtx.transpose());
    jtz -= jtx * ldlt.solve(xtz);
    finite = jtj.allFinite() && jtz.allFinite();
  }
  if (!finite) return;  // a diverged prediction teaches nothing
  Eigen::Map<Matrix> a(information_);
  Eigen::Map<Vector> b(information_vector_);
  // Forgetting only as far as the window informs: a window whose information, over the prior
  // ranges' variances, is below one (a robot standing still) keeps what earlier windows gave,
  // so a payload found while walking is kept while standing.
  double informs = 0;
  for (int p = 0; p < P; ++p)
    if (active_[p]) informs += inv_var * jtj(p, p) * (hi_[p] - lo_[p]) * (hi_[p] - lo_[p]) / 12.0;
  const double lambda = 1.0 - (1.0 - config_.forgetting) * std::min(1.0, informs);
  for (int p = 0; p < P; ++p) {
    const double prior_b = prior_information_[p] * prior_mean_[p];
    b[p] = lambda * (b[p] - prior_b) + prior_b + inv_var * jtz[p];
    for (int q = 0; q < P; ++q) {
      const double prior = p == q ? prior_information_[p] : 0.0;
      a(p, q) = lambda * (a(p, q) - prior) + prior + inv_var * jtj(p, q);
    }
  }
  double target[P];
  std::copy(theta_, theta_ + P, target);
  if (fits_position_)
    SolveLeading<P>(information_, information_vector_, target);
  else
    SolveLeading<kLeading>(information_, information_vector_, target);
  for (int p = 0; p < P; ++p) {
    if (!active_[p] || !std::isfinite(target[p])) continue;
    const double limit = config_.max_step * (hi_[p] - lo_[p]);
    theta_[p] =
        std::clamp(theta_[p] + std::clamp(target[p] - theta_[p], -limit, limit), lo_[p], hi_[p]);
  }
}

PlannedParameters ModelIdentifier::planned() const {
  PlannedParameters out;
  for (int p = 0; p < P; ++p) {
    out.value[p] = estimate_.planned[p];
    out.apply[p] = planned_mask_[p];
  }
  return out;
}

void ModelIdentifier::UpdateEstimate() {
  double variance[P] = {};
  if (fits_position_)
    VarianceLeading<P>(information_, variance);
  else
    VarianceLeading<kLeading>(information_, variance);
  for (int p = 0; p < P; ++p) {
    IdentifyEstimate& e = estimate_;
    e.mean[p] = theta_[p];
    if (!active_[p]) {
      e.planned[p] = nominal_[p];
      continue;
    }
    e.std[p] = std::sqrt(std::max(0.0, variance[p]));
    e.identified[p] = e.std[p] < config_.identified_ratio * e.prior_std[p];
    const double deviation = std::abs(theta_[p] - nominal_[p]);
    planned_mask_[p] = e.identified[p] && config_.Plans(p) &&
                       deviation > config_.plan_min_deviation_std * e.std[p];
    e.planned[p] = planned_mask_[p] ? theta_[p] : nominal_[p];
  }
}

}  // namespace wbmppi
