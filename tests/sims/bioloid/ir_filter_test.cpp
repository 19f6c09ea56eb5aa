#include "sims/bioloid/ir_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace skygraph::bioloid {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The second-order low-pass filter of the audio-EQ cookbook written out as its difference
// equation, a0 y[n] = b0 x[n] + b1 x[n-1] + b2 x[n-2] - a1 y[n-1] - a2 y[n-2], from rest at
// `steady`.
std::vector<double> lowPass(const std::vector<double>& x, double f, double q, double dt,
                            double steady) {
  const double w0 = 2 * kPi * f * dt, alpha = std::sin(w0) / (2 * q), c = std::cos(w0);
  const double b0 = (1 - c) / 2, b1 = 1 - c, b2 = (1 - c) / 2;
  const double a0 = 1 + alpha, a1 = -2 * c, a2 = 1 - alpha;
  std::vector<double> y;
  double x1 = steady, x2 = steady, y1 = steady, y2 = steady;
  for (double xn : x) {
    const double yn = (b0 * xn + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2) / a0;
    x2 = x1;
    x1 = xn;
    y2 = y1;
    y1 = yn;
    y.push_back(yn);
  }
  return y;
}

// Section 2.4.3's d_IR and v_IR against their formula: d_IR = LPF(d), v_IR = LPF(-(d_IR(t) -
// d_IR(t - dt)) / dt), both 0.5 Hz, Q 0.8, at the 0.1 s cycle.
TEST(IRFilter, FollowsItsFormula) {
  const double dt = 0.1, d0 = 0.8;
  std::vector<double> d;
  for (int n = 0; n < 120; ++n) d.push_back(d0 - 0.04 * n * dt + 0.01 * std::sin(1.7 * n));
  const std::vector<double> d_ir = lowPass(d, 0.5, 0.8, dt, d0);
  std::vector<double> diff;
  for (size_t n = 0; n < d.size(); ++n) diff.push_back(-(d_ir[n] - (n ? d_ir[n - 1] : d0)) / dt);
  const std::vector<double> v_ir = lowPass(diff, 0.5, 0.8, dt, 0.0);

  IRFilter f;
  f.reset(d0);
  EXPECT_DOUBLE_EQ(f.distance(), d0);
  EXPECT_DOUBLE_EQ(f.velocity(), 0.0);
  for (size_t n = 0; n < d.size(); ++n) {
    f.update(d[n], dt);
    ASSERT_NEAR(f.distance(), d_ir[n], 1e-12) << n;
    ASSERT_NEAR(f.velocity(), v_ir[n], 1e-12) << n;
  }
  // Approaching at 4 cm/s, v_IR settles there once the filters have caught up.
  EXPECT_NEAR(f.velocity(), 0.04, 0.005);
}

TEST(IRFilter, AConstantReadingHasNoTransientAndAResetForgetsThePast) {
  IRFilter f;
  f.reset(0.5);
  for (int n = 0; n < 20; ++n) {
    f.update(0.5, 0.1);
    EXPECT_DOUBLE_EQ(f.distance(), 0.5);
    EXPECT_DOUBLE_EQ(f.velocity(), 0.0);
  }
  f.update(0.1, 0.1);
  EXPECT_LT(f.distance(), 0.5);
  EXPECT_GT(f.velocity(), 0.0);
  f.reset(1.0);
  f.update(1.0, 0.1);
  EXPECT_DOUBLE_EQ(f.distance(), 1.0);
  EXPECT_DOUBLE_EQ(f.velocity(), 0.0);
}

TEST(IRFilter, RefusesACutoffAboveHalfTheControlRate) {
  EXPECT_THROW(IRFilter(0.0), std::invalid_argument);
  IRFilter f(6.0);
  f.reset(0.5);
  EXPECT_THROW(f.update(0.5, 0.1), std::invalid_argument);  // 6 Hz >= 5 Hz, half of 10 Hz
}

}  // namespace
}  // namespace skygraph::bioloid
