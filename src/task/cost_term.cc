#include "wbmppi/task/cost_term.h"

#include <cmath>

namespace wbmppi {

double ApplyNorm(Norm norm, const double* r, const double* s, int n, double delta) {
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double scale = s ? s[i] : 1.0;
    switch (norm) {
      case Norm::kQuadratic:
        sum += scale * r[i] * r[i];
        break;
      case Norm::kL1:
        sum += scale * std::abs(r[i]);
        break;
      case Norm::kSmoothL1:
        sum += scale * (std::sqrt(r[i] * r[i] + delta * delta) - delta);
        break;
    }
  }
  return sum;
}

}  // namespace wbmppi
