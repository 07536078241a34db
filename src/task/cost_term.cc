#include "wbmppi/task/cost_term.h"

#include <cmath>

namespace wbmppi {

double ApplyNorm(Norm norm, const double* r, const double* s, int n, double delta) {
  // One loop per norm, with and without scales: the rollouts call this for every term of every
  // step. A missing scale is 1, and (1 * x) * y is x * y exactly, so both loops give the same bits.
  double sum = 0;
  switch (norm) {
    case Norm::kQuadratic:
      if (s)
        for (int i = 0; i < n; ++i) sum += s[i] * r[i] * r[i];
      else
        for (int i = 0; i < n; ++i) sum += r[i] * r[i];
      break;
    case Norm::kL1:
      if (s)
        for (int i = 0; i < n; ++i) sum += s[i] * std::abs(r[i]);
      else
        for (int i = 0; i < n; ++i) sum += std::abs(r[i]);
      break;
    case Norm::kSmoothL1:
      for (int i = 0; i < n; ++i)
        sum += (s ? s[i] : 1.0) * (std::sqrt(r[i] * r[i] + delta * delta) - delta);
      break;
  }
  return sum;
}

}  // namespace wbmppi
