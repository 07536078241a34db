#pragma once
/// @file
/// A cost term = residual r (a named function of the state) -> norm -> weight (Crocoddyl style).

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "wbmppi/config/fields.h"

namespace wbmppi {

/// Norms that turn a residual vector into a scalar, with per-dimension scales s_i.
enum class Norm {
  kQuadratic,  ///< sum_i s_i r_i^2
  kL1,         ///< sum_i s_i |r_i|
  kSmoothL1,   ///< sum_i s_i (sqrt(r_i^2 + delta^2) - delta): quadratic near 0, L1 far away
};

inline const EnumNames<Norm>& NormNames() {
  static const EnumNames<Norm> names = {
      {"quadratic", Norm::kQuadratic}, {"l1", Norm::kL1}, {"smooth_l1", Norm::kSmoothL1}};
  return names;
}

/// Evaluates the norm of r (size n) with scales s (size n, or nullptr for ones). Allocation-free.
double ApplyNorm(Norm norm, const double* r, const double* s, int n, double delta);

/// Config of one term. `residual` names a residual of the task (validated by the task).
template <class Residual>
struct CostTermConfig {
  Residual residual{};
  Norm norm = Norm::kQuadratic;
  double weight = 1.0;
  std::vector<double> scale;   ///< empty = all ones; otherwise one per residual dimension
  double delta = 0.1;          ///< smooth_l1 transition [residual units]
  std::string site;            ///< site residuals: the MJCF site they measure
  std::string body;            ///< body residuals: the MJCF body whose origin they measure
  std::vector<double> target;  ///< site/body residuals: target height (1) or position (3),
                               ///< world [m]
  /// Walk tasks: the goal phases in which the term counts, as indices into task.goals from 0
  /// (empty: every phase). A stand after a walk can hold its spot harder than the walk may.
  std::vector<int> phases;

  /// Whether the term counts in goal phase `phase` (its `phases`).
  bool CountsIn(int phase) const {
    return phases.empty() || std::find(phases.begin(), phases.end(), phase) != phases.end();
  }
};

/// The residual names of `costs`, in order (the live weights' labels).
template <class Residual>
std::vector<std::string> CostTermNames(const std::vector<CostTermConfig<Residual>>& costs,
                                       const EnumNames<Residual>& names) {
  std::vector<std::string> out;
  for (const CostTermConfig<Residual>& t : costs)
    for (const auto& [name, kind] : names)
      if (kind == t.residual) out.push_back(name);
  return out;
}

/// Sets term `term`'s weight; false (and nothing changed) for an unknown term or a weight that is
/// negative or not finite.
template <class Residual>
bool SetCostTermWeight(std::vector<CostTermConfig<Residual>>& costs, int term, double weight) {
  if (term < 0 || term >= static_cast<int>(costs.size())) return false;
  if (!(weight >= 0) || !std::isfinite(weight)) return false;
  costs[term].weight = weight;
  return true;
}

}  // namespace wbmppi
