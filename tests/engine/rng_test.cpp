#include "engine/core/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace skygraph {
namespace {

TEST(Rng, SameSeedSameNumbers) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next();
    EXPECT_EQ(x, b.next());
    differs = differs || x != c.next();
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, ModuleStreamsDependOnIdNotOrder) {
  Rng a = Rng::forModule(7, "learner");
  Rng b = Rng::forModule(7, "walk");
  Rng a2 = Rng::forModule(7, "learner");
  EXPECT_EQ(a.next(), a2.next());
  EXPECT_NE(Rng::forModule(7, "learner").next(), b.next());
  EXPECT_NE(Rng::forModule(7, "learner").next(), Rng::forModule(8, "learner").next());
}

TEST(Rng, StateRoundTripContinuesTheStream) {
  Rng a(5);
  for (int i = 0; i < 10; ++i) a.next();
  Rng b(999);
  b.setState(a.state());
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.uniform(), b.uniform());
}

TEST(Rng, UniformIntCoversRangeEvenly) {
  Rng r(3);
  std::vector<int> counts(6, 0);
  const int n = 60000;
  for (int i = 0; i < n; ++i) {
    const int k = r.uniformInt(6);
    ASSERT_GE(k, 0);
    ASSERT_LT(k, 6);
    ++counts[static_cast<size_t>(k)];
  }
  // 5 standard deviations of a binomial(60000, 1/6) count: 5 * sqrt(60000 * 1/6 * 5/6) = 456.
  for (int c : counts) EXPECT_NEAR(c, n / 6, 456);
}

TEST(Rng, UniformAndNormalMoments) {
  Rng r(11);
  const int n = 100000;
  double su = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    const double z = r.normal();
    ASSERT_TRUE(std::isfinite(z));
    sn += z;
    sn2 += z * z;
  }
  // Bounds are 5 standard errors: sqrt(1/12 / n) = 0.0009, sqrt(1 / n) = 0.0032, sqrt(2 / n).
  EXPECT_NEAR(su / n, 0.5, 0.0046);
  EXPECT_NEAR(sn / n, 0.0, 0.016);
  EXPECT_NEAR(sn2 / n, 1.0, 0.023);
}

}  // namespace
}  // namespace skygraph
