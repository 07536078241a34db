#include "wbmppi/planner/plan.h"

#include <algorithm>

namespace wbmppi {

Plan::Plan(const SplineBasis& basis, int nu)
    : basis_(basis),
      nu_(nu),
      values_(static_cast<std::size_t>(basis.knots()) * nu, 0.0),
      weights_(basis.knots(), 0.0) {}

void Plan::Evaluate(double t, double* u) const {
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
  weights_.resize(other.weights_.size());
}

}  // namespace wbmppi
