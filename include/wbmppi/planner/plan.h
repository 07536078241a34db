#pragma once
/// @file
/// A time-indexed control plan: knots at absolute times and the spline between them.

#include <vector>

#include "wbmppi/planner/interpolation.h"

namespace wbmppi {

/// The planner's output. Knot j lies at absolute time start_time() + basis.times()[j]; between
/// knots the controls follow the basis' interpolation; before the first and after the last knot the
/// end values are held. A plan may carry a feedforward (planner.feedforward): rows of controls at
/// fixed times, added to the spline, which then holds offsets from it. Evaluate() can be called for
/// any time, which is what a controller running while plant time moves on needs. Copyable; copying
/// allocates (do it outside hot paths, or with CopyFrom(), which allocates only when the other plan
/// has more knots, controls or feedforward rows).
class Plan {
 public:
  /// @param basis knot layout relative to the start time. @param nu controls per knot.
  Plan(const SplineBasis& basis, int nu);

  int nu() const { return nu_; }
  int knots() const { return basis_.knots(); }
  double start_time() const { return start_time_; }
  const SplineBasis& basis() const { return basis_; }

  /// Knot values, knot-major: knot j, control i at [j * nu + i].
  double* knot_values() { return values_.data(); }
  const double* knot_values() const { return values_.data(); }

  void set_start_time(double t) { start_time_ = t; }

  /// Writes the nu controls at absolute time t [s] to u: the spline plus the feedforward.
  /// Allocation-free.
  void Evaluate(double t, double* u) const;
  /// The spline alone at absolute time t [s] (without the feedforward). Allocation-free.
  void EvaluateSpline(double t, double* u) const;

  /// Sets the feedforward: `count` rows of nu controls, row k at absolute time start + k * dt [s]
  /// (dt > 0 when count > 1), linear between rows, the end rows held outside them. count 0 removes
  /// it. Allocation-free for up to the rows reserved (ReserveFeedforward) or set before.
  void SetFeedforward(const double* rows, int count, double start, double dt);
  void ReserveFeedforward(int rows);
  /// Feedforward rows (0: none).
  int feedforward_rows() const { return ff_rows_; }
  const double* feedforward() const { return ff_.data(); }
  double feedforward_start() const { return ff_start_; }
  double feedforward_dt() const { return ff_dt_; }

  /// Copies another plan, its knot layout (basis) included; allocation-free when `other` has no
  /// more knots and controls than this plan had.
  void CopyFrom(const Plan& other);

 private:
  SplineBasis basis_;
  int nu_;
  double start_time_ = 0;
  std::vector<double> values_;
  std::vector<double> ff_;  // ff_rows_ x nu
  int ff_rows_ = 0;
  double ff_start_ = 0, ff_dt_ = 0;
  mutable std::vector<double> weights_;  // scratch, one per knot
};

}  // namespace wbmppi
