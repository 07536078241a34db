#pragma once
/// @file
/// Spline interpolation of control knots, as a fixed linear basis.
///
/// Every scheme here is linear in the knot values: u(t) = sum_j w_j(t) * knot_j. `SplineBasis`
/// computes the weights w_j(t) once per knot layout, so interpolating a sample is a small matrix
/// product and evaluating a plan at any time needs no allocation.

#include <vector>

namespace wbmppi {

/// Times closer than this to a knot count as at the knot for the piecewise-constant schemes [s]
/// (direct, zero): far above the rounding of a time summed from a million plant steps (~1e-10 s),
/// far below any step (1e-4 s or more).
inline constexpr double kKnotTimeTolerance = 1e-9;

/// How controls between knots are obtained.
enum class Interpolation {
  kDirect,  ///< one knot per planning step, held for that step (no spline; i.i.d. noise per step)
  kZero,  ///< zero-order hold: the value of the latest knot at or before t; K knots hold T/K steps
          ///< each (knot j at j T dt / K)
  kLinear,  ///< piecewise linear between knots
  kCubic,   ///< cubic spline through the knots with not-a-knot end conditions; for 4 knots this is
            ///< the single cubic polynomial through them, for 2 knots a line, for 3 a parabola
};

/// Weights of each knot at a time, for knots at fixed, strictly increasing times.
class SplineBasis {
 public:
  /// @param knot_times strictly increasing knot times [s] (at least 1; at least 2 for
  /// linear/cubic). Throws ConfigError on an invalid layout.
  SplineBasis(Interpolation interpolation, std::vector<double> knot_times);

  int knots() const { return static_cast<int>(times_.size()); }
  Interpolation interpolation() const { return interpolation_; }
  const std::vector<double>& times() const { return times_; }

  /// Writes the K weights at time t [s] to `w`. Outside [first, last] knot time the end values are
  /// held. Allocation-free.
  void Weights(double t, double* w) const;

 private:
  int Segment(double t) const;

  Interpolation interpolation_;
  std::vector<double> times_;
  // Cubic: for basis function j on segment s, coefficients c0..c3 of sum c_i (t - t_s)^i, stored at
  // coeffs_[(j * (K - 1) + s) * 4 + i].
  std::vector<double> coeffs_;
};

}  // namespace wbmppi
