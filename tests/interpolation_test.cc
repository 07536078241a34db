#include "wbmppi/planner/interpolation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "wbmppi/config/config_error.h"
#include "wbmppi/planner/plan.h"

namespace wbmppi {
namespace {

// Interpolates knot values sampled from f at the knot times and evaluates at t.
template <class F>
double Interpolate(const SplineBasis& b, F f, double t) {
  std::vector<double> w(b.knots());
  b.Weights(t, w.data());
  double u = 0;
  for (int j = 0; j < b.knots(); ++j) u += w[j] * f(b.times()[j]);
  return u;
}

std::vector<double> Knots(int k, double span) {
  std::vector<double> t(k);
  for (int j = 0; j < k; ++j) t[j] = span * j / (k - 1);
  return t;
}

TEST(InterpolationTest, CubicReproducesACubicThroughFourKnots) {
  // The paper's layout: 4 knots over steps 0..39 at dt 0.01.
  SplineBasis b(Interpolation::kCubic, Knots(4, 0.39));
  auto f = [](double t) { return 0.3 - 2.0 * t + 5.0 * t * t - 7.0 * t * t * t; };
  for (double t = 0; t <= 0.39; t += 0.005) EXPECT_NEAR(Interpolate(b, f, t), f(t), 1e-10) << t;
}

TEST(InterpolationTest, CubicNotAKnotReproducesCubicsWithMoreKnots) {
  for (int k : {5, 6, 9}) {
    std::vector<double> t = {0.0, 0.05, 0.13, 0.2, 0.31, 0.4, 0.52, 0.61, 0.7};
    t.resize(k);
    SplineBasis b(Interpolation::kCubic, t);
    auto f = [](double x) { return 1.0 + x - 3.0 * x * x + 2.0 * x * x * x; };
    for (double x = 0; x <= t.back(); x += 0.01) EXPECT_NEAR(Interpolate(b, f, x), f(x), 1e-9);
  }
}

TEST(InterpolationTest, CubicWithThreeKnotsIsTheParabolaAndWithTwoTheLine) {
  SplineBasis b3(Interpolation::kCubic, Knots(3, 1.0));
  auto quad = [](double x) { return 2.0 - x + 4.0 * x * x; };
  for (double x = 0; x <= 1.0; x += 0.05) EXPECT_NEAR(Interpolate(b3, quad, x), quad(x), 1e-10);
  SplineBasis b2(Interpolation::kCubic, Knots(2, 1.0));
  auto line = [](double x) { return 2.0 - 3.0 * x; };
  for (double x = 0; x <= 1.0; x += 0.05) EXPECT_NEAR(Interpolate(b2, line, x), line(x), 1e-12);
}

TEST(InterpolationTest, CubicPassesThroughItsKnots) {
  SplineBasis b(Interpolation::kCubic, Knots(6, 1.0));
  std::vector<double> w(6);
  for (int j = 0; j < 6; ++j) {
    b.Weights(b.times()[j], w.data());
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(w[i], i == j ? 1.0 : 0.0, 1e-12);
  }
}

TEST(InterpolationTest, LinearIsExactOnLines) {
  SplineBasis b(Interpolation::kLinear, {0.0, 0.1, 0.25, 0.4});
  auto f = [](double t) { return -1.5 + 4.0 * t; };
  for (double t = 0; t <= 0.4; t += 0.007) EXPECT_NEAR(Interpolate(b, f, t), f(t), 1e-12);
  // Between two knots it is the chord, not a curve.
  auto g = [](double t) { return t * t; };
  EXPECT_NEAR(Interpolate(b, g, 0.05), 0.5 * (0.0 + 0.01), 1e-12);
}

TEST(InterpolationTest, ZeroOrderHoldsTheLatestKnot) {
  SplineBasis b(Interpolation::kZero, {0.0, 0.1, 0.2});
  auto f = [](double t) { return t < 0.05 ? 3.0 : (t < 0.15 ? -1.0 : 7.0); };
  EXPECT_EQ(Interpolate(b, f, 0.0), 3.0);
  EXPECT_EQ(Interpolate(b, f, 0.099), 3.0);
  EXPECT_EQ(Interpolate(b, f, 0.1), -1.0);
  EXPECT_EQ(Interpolate(b, f, 0.19), -1.0);
  EXPECT_EQ(Interpolate(b, f, 0.2), 7.0);
}

TEST(InterpolationTest, EndValuesAreHeldOutsideTheKnots) {
  for (auto kind : {Interpolation::kZero, Interpolation::kLinear, Interpolation::kCubic}) {
    SplineBasis b(kind, Knots(4, 0.3));
    auto f = [](double t) { return 1.0 + t + t * t; };
    EXPECT_NEAR(Interpolate(b, f, -1.0), f(0.0), 1e-12);
    EXPECT_NEAR(Interpolate(b, f, 5.0), f(0.3), 1e-12);
  }
}

TEST(InterpolationTest, WeightsSumToOne) {
  for (auto kind : {Interpolation::kDirect, Interpolation::kZero, Interpolation::kLinear,
                    Interpolation::kCubic}) {
    SplineBasis b(kind, Knots(5, 0.4));
    std::vector<double> w(5);
    for (double t = 0; t <= 0.4; t += 0.013) {
      b.Weights(t, w.data());
      double sum = 0;
      for (double x : w) sum += x;
      EXPECT_NEAR(sum, 1.0, 1e-12);
    }
  }
}

TEST(InterpolationTest, InvalidLayoutsAreRejected) {
  EXPECT_THROW(SplineBasis(Interpolation::kCubic, {0.0}), ConfigError);
  EXPECT_THROW(SplineBasis(Interpolation::kLinear, {0.0, 0.0, 1.0}), ConfigError);
  EXPECT_THROW(SplineBasis(Interpolation::kZero, {}), ConfigError);
}

TEST(PlanTest, EvaluatesAtAbsoluteTime) {
  SplineBasis b(Interpolation::kLinear, {0.0, 0.2});
  Plan plan(b, 2);
  double* v = plan.knot_values();
  v[0] = 0;
  v[1] = 10;  // knot 0
  v[2] = 1;
  v[3] = 20;  // knot 1
  plan.set_start_time(5.0);
  double u[2];
  plan.Evaluate(5.1, u);
  EXPECT_NEAR(u[0], 0.5, 1e-12);
  EXPECT_NEAR(u[1], 15.0, 1e-12);
  plan.Evaluate(9.0, u);
  EXPECT_NEAR(u[1], 20.0, 1e-12);
}

}  // namespace
}  // namespace wbmppi
