#include "wbmppi/planner/interpolation.h"

#include <Eigen/Dense>
#include <algorithm>

#include "wbmppi/config/config_error.h"

namespace wbmppi {

namespace {

// Coefficients of the not-a-knot cubic spline through (times, values), 4 per segment.
Eigen::VectorXd NotAKnotCoefficients(const std::vector<double>& t, const Eigen::VectorXd& y) {
  const int k = static_cast<int>(t.size());
  const int segments = k - 1;
  const int n = 4 * segments;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  int row = 0;
  for (int s = 0; s < segments; ++s) {  // interpolation at both ends of every segment
    const double h = t[s + 1] - t[s];
    a(row, 4 * s) = 1;
    b(row++) = y(s);
    for (int i = 0; i < 4; ++i) a(row, 4 * s + i) = std::pow(h, i);
    b(row++) = y(s + 1);
  }
  for (int s = 0; s + 1 < segments; ++s) {  // C1 and C2 continuity at interior knots
    const double h = t[s + 1] - t[s];
    a(row, 4 * s + 1) = 1;
    a(row, 4 * s + 2) = 2 * h;
    a(row, 4 * s + 3) = 3 * h * h;
    a(row++, 4 * (s + 1) + 1) = -1;
    a(row, 4 * s + 2) = 2;
    a(row, 4 * s + 3) = 6 * h;
    a(row++, 4 * (s + 1) + 2) = -2;
  }
  // Not-a-knot: third derivative continuous at the second and the second-to-last knot.
  a(row, 3) = 1;
  a(row++, 7) = -1;
  a(row, 4 * (segments - 2) + 3) = 1;
  a(row++, 4 * (segments - 1) + 3) = -1;
  return a.fullPivLu().solve(b);
}

// Lagrange basis polynomial j over `t` (2 or 3 points), expanded at t[s] for segment s.
void LagrangeCoefficients(const std::vector<double>& t, int j, int s, double* c) {
  const int k = static_cast<int>(t.size());
  // Evaluate the polynomial at 4 points and fit the local cubic exactly (degree <= 2 here).
  Eigen::Matrix4d v;
  Eigen::Vector4d y;
  for (int p = 0; p < 4; ++p) {
    const double x = t[s] + 0.25 * p * (t[s + 1] - t[s]);
    double l = 1;
    for (int m = 0; m < k; ++m)
      if (m != j) l *= (x - t[m]) / (t[j] - t[m]);
    for (int i = 0; i < 4; ++i) v(p, i) = std::pow(x - t[s], i);
    y(p) = l;
  }
  Eigen::Vector4d sol = v.fullPivLu().solve(y);
  for (int i = 0; i < 4; ++i) c[i] = sol(i);
}

}  // namespace

SplineBasis::SplineBasis(Interpolation interpolation, std::vector<double> knot_times)
    : interpolation_(interpolation), times_(std::move(knot_times)) {
  const int k = knots();
  if (k < 1) throw ConfigError("spline: at least one knot is required");
  if ((interpolation_ == Interpolation::kLinear || interpolation_ == Interpolation::kCubic) &&
      k < 2)
    throw ConfigError("spline: linear and cubic interpolation need at least 2 knots");
  for (int j = 1; j < k; ++j)
    if (!(times_[j] > times_[j - 1]))
      throw ConfigError("spline: knot times must be strictly increasing");
  if (interpolation_ != Interpolation::kCubic) return;
  coeffs_.assign(static_cast<std::size_t>(k) * (k - 1) * 4, 0.0);
  for (int j = 0; j < k; ++j) {
    if (k >= 4) {
      Eigen::VectorXd y = Eigen::VectorXd::Zero(k);
      y(j) = 1;
      Eigen::VectorXd c = NotAKnotCoefficients(times_, y);
      for (int s = 0; s < k - 1; ++s)
        for (int i = 0; i < 4; ++i) coeffs_[(j * (k - 1) + s) * 4 + i] = c(4 * s + i);
    } else {
      for (int s = 0; s < k - 1; ++s)
        LagrangeCoefficients(times_, j, s, &coeffs_[(j * (k - 1) + s) * 4]);
    }
  }
}

int SplineBasis::Segment(double t) const {
  // Index s of the segment [t_s, t_{s+1}) containing t; t is already clamped to the knot range.
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  int s = static_cast<int>(it - times_.begin()) - 1;
  return std::clamp(s, 0, std::max(0, knots() - 2));
}

void SplineBasis::Weights(double t, double* w) const {
  const int k = knots();
  std::fill(w, w + k, 0.0);
  if (k == 1) {
    w[0] = 1;
    return;
  }
  const double tc = std::clamp(t, times_.front(), times_.back());
  const int s = Segment(tc);
  switch (interpolation_) {
    case Interpolation::kDirect:
    case Interpolation::kZero: {
      // The latest knot at or before t, with times within kKnotTimeTolerance of a knot counted as
      // at it: plant time accumulates in small steps and lands a hair below a knot as often as on
      // it.
      const auto it = std::upper_bound(times_.begin(), times_.end(), tc + kKnotTimeTolerance);
      w[std::max(0, static_cast<int>(it - times_.begin()) - 1)] = 1;
      return;
    }
    case Interpolation::kLinear: {
      const double a = (tc - times_[s]) / (times_[s + 1] - times_[s]);
      w[s] = 1 - a;
      w[s + 1] = a;
      return;
    }
    case Interpolation::kCubic: {
      const double x = tc - times_[s];
      for (int j = 0; j < k; ++j) {
        const double* c = &coeffs_[(j * (k - 1) + s) * 4];
        w[j] = c[0] + x * (c[1] + x * (c[2] + x * c[3]));
      }
      return;
    }
  }
}

}  // namespace wbmppi
