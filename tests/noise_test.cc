#include "wbmppi/planner/noise.h"

#include <gtest/gtest.h>

#include <cmath>

namespace wbmppi {
namespace {

TEST(NoiseTest, SameKeySameStream) {
  NoiseStream a(42, 7, 3), b(42, 7, 3);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.Normal(), b.Normal());
}

TEST(NoiseTest, DifferentKeysDiffer) {
  NoiseStream a(42, 7, 3), b(42, 7, 4), c(42, 8, 3), d(43, 7, 3);
  const double x = a.Normal();
  EXPECT_NE(x, b.Normal());
  EXPECT_NE(x, c.Normal());
  EXPECT_NE(x, d.Normal());
}

TEST(NoiseTest, StandardNormalMoments) {
  // 200k draws: the standard error of the mean is 1/sqrt(2e5) = 0.0022; 5 sigma bounds below.
  NoiseStream s(1, 0, 0);
  const int n = 200000;
  double sum = 0, sum2 = 0, sum4 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = s.Normal();
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.011);
  EXPECT_NEAR(sum2 / n, 1.0, 0.016);  // var of x^2 is 2 -> se 0.0032
  EXPECT_NEAR(sum4 / n, 3.0, 0.15);   // var of x^4 is 96 -> se 0.022
}

TEST(NoiseTest, UniformInUnitInterval) {
  NoiseStream s(9, 9, 9);
  for (int i = 0; i < 10000; ++i) {
    const double u = s.Uniform();
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
}

}  // namespace
}  // namespace wbmppi
