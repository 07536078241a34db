#include "wbmppi/planner/plan.h"

#include <algorithm>

namespace wbmppi {

Plan::Plan(const SplineBasis& basis, int nu)
    : basis_(basis),
      nu_(nu),
      values_(static_cast<std::size_t>(basis.knots()) * nu, 0.0),
      weights_(basis.knots(), 0.0) {}

void Plan::Evaluate(double t, double* u) const {
  EvaluateSpline(t, u);
  if (ff_rows_ == 0) return;
  const double x = ff_rows_ > 1 ? std::clamp((t - ff_start_) / ff_dt_, 0.0, ff_rows_ - 1.0) : 0.0;
  const int k = std::min(static_cast<int>(x), ff_rows_ - 1);
  const double* a = &ff_[static_cast<std::size_t>(k) * nu_];
  if (k == ff_rows_ - 1) {
    for (int i = 0; i < nu_; ++i) u[i] += a[i];
    return;
  }
  const double w = x - k;
  const double* b = a + nu_;
  for (int i = 0; i < nu_; ++i) u[i] += (1 - w) * a[i] + w * b[i];
}

void Plan::SetFeedforward(const double* rows, int count, double start, double dt) {
  ff_.resize(static_cast<std::size_t>(count) * nu_);
  std::copy(rows, rows + static_cast<std::size_t>(count) * nu_, ff_.begin());
  ff_rows_ = count;
  ff_start_ = start;
  ff_dt_ = dt;
}

void Plan::ReserveFeedforward(int rows) { ff_.reserve(static_cast<std::size_t>(rows) * nu_); }

void Plan::EvaluateSpline(double t, double* u) const {
  basis_.Weights(t - start_time_, weights_.data());
  std::fill(u, u + nu_, 0.0);
  for (int j = 0; j < knots(); ++j) {
    const double w = weights_[j];
    if (w == 0) continue;
    const double* k = &values_[static_cast<std::size_t>(j) * nu_];
    for (int i = 0; i < nu_; ++i) u[i] += w * k[i];
  }
}

void Plan::CopyFrom(const Plan& other) {
  // Vector assignment reuses the storage when the sizes agree: no allocation for a plan of the
  // same shape, a correct copy (knot times included) for any other.
  basis_ = other.basis_;
  nu_ = other.nu_;
  start_time_ = other.start_time_;
  values_ = other.values_;
  ff_ = other.ff_;
  ff_rows_ = other.ff_rows_;
  ff_start_ = other.ff_start_;
  ff_dt_ = other.ff_dt_;
  weights_.resize(other.weights_.size());
}

}  // namespace wbmppi
