#include "nodes/fa/selection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace skygraph::fa {
namespace {

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double e : v) x(i++) = e;
  return x;
}

struct Uniform {
  explicit Uniform(unsigned seed) : engine(seed) {}
  double operator()() { return std::uniform_real_distribution<double>(0.0, 1.0)(engine); }
  std::mt19937_64 engine;
};

std::vector<int> counts(const Eigen::VectorXd& values, double tau, int draws, unsigned seed) {
  Uniform uniform(seed);
  std::vector<int> n(static_cast<size_t>(values.size()), 0);
  for (int k = 0; k < draws; ++k) ++n[static_cast<size_t>(boltzmannSelect(values, tau, uniform))];
  return n;
}

// Each frequency within 5 standard errors of its probability.
void expectFrequencies(const std::vector<int>& n, const Eigen::VectorXd& p, int draws) {
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    const double f = static_cast<double>(n[static_cast<size_t>(i)]) / draws;
    const double se = std::sqrt(p(i) * (1 - p(i)) / draws);
    EXPECT_NEAR(f, p(i), 5 * se + 1e-12) << "choice " << i;
  }
}

TEST(BoltzmannSelection, ProbabilitiesAreEq25) {
  const Eigen::VectorXd q = vec({0.0, 0.1, -0.2, 0.05});
  const double tau = 0.1;
  Eigen::VectorXd p;
  boltzmannProbabilities(q, tau, p);
  const double z = std::exp(0.0) + std::exp(1.0) + std::exp(-2.0) + std::exp(0.5);
  EXPECT_NEAR(p(0), std::exp(0.0) / z, 1e-15);
  EXPECT_NEAR(p(1), std::exp(1.0) / z, 1e-15);
  EXPECT_NEAR(p(2), std::exp(-2.0) / z, 1e-15);
  EXPECT_NEAR(p(3), std::exp(0.5) / z, 1e-15);
}

TEST(BoltzmannSelection, FrequenciesFollowEq25) {
  const Eigen::VectorXd q = vec({0.0, 0.1, -0.2, 0.05, 0.1});
  for (double tau : {0.05, 0.1, 1.0}) {
    Eigen::VectorXd p;
    boltzmannProbabilities(q, tau, p);
    constexpr int kDraws = 200000;
    expectFrequencies(counts(q, tau, kDraws, 5), p, kDraws);
  }
}

TEST(BoltzmannSelection, LargeValuesDoNotOverflow) {
  const Eigen::VectorXd q = vec({1e6, 1e6 - 1, 1e6 - 2});
  Eigen::VectorXd p;
  boltzmannProbabilities(q, 1.0, p);
  const double z = 1 + std::exp(-1.0) + std::exp(-2.0);
  EXPECT_NEAR(p(0), 1 / z, 1e-15);
  EXPECT_NEAR(p(2), std::exp(-2.0) / z, 1e-15);
  constexpr int kDraws = 100000;
  expectFrequencies(counts(q, 1.0, kDraws, 6), p, kDraws);
}

TEST(BoltzmannSelection, ZeroTemperatureIsGreedyWithRandomTies) {
  const Eigen::VectorXd q = vec({1.0, 3.0, 3.0, 2.0});
  const Eigen::VectorXd p_expected = vec({0.0, 0.5, 0.5, 0.0});
  for (double tau : {0.0, 1e-300, -1.0}) {
    Eigen::VectorXd p;
    boltzmannProbabilities(q, tau, p);
    EXPECT_TRUE(p.isApprox(p_expected)) << "tau " << tau << ": " << p.transpose();
    constexpr int kDraws = 20000;
    const std::vector<int> n = counts(q, tau, kDraws, 7);
    EXPECT_EQ(n[0] + n[3], 0) << "tau " << tau;
    expectFrequencies(n, p_expected, kDraws);
  }
  EXPECT_EQ(counts(vec({-1.0, 4.0, 2.0}), 0.0, 100, 8), (std::vector<int>{0, 100, 0}));
}

TEST(BoltzmannSelection, InfiniteTemperatureIsUniform) {
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::VectorXd p;
  boltzmannProbabilities(vec({1.0, -5.0, 2.0}), inf, p);
  EXPECT_TRUE(p.isApprox(Eigen::VectorXd::Constant(3, 1.0 / 3)));
  // A value of -inf is never chosen, even at tau = inf.
  boltzmannProbabilities(vec({1.0, -inf}), inf, p);
  EXPECT_TRUE(p.isApprox(vec({1.0, 0.0})));
  EXPECT_EQ(counts(vec({-inf, 0.0, -inf}), 1.0, 100, 9), (std::vector<int>{0, 100, 0}));
}

TEST(BoltzmannSelection, DrawsExactlyOnce) {
  int calls = 0;
  auto uniform = [&calls] {
    ++calls;
    return 0.999999;
  };
  EXPECT_EQ(boltzmannSelect(vec({0.0, 1.0, 0.5}), 0.3, uniform), 2);
  EXPECT_EQ(boltzmannSelect(vec({0.0, 1.0, 1.0}), 0.0, uniform), 2);
  EXPECT_EQ(boltzmannSelect(vec({7.0}), 0.0, uniform), 0);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(boltzmannSelect(vec({0.0, 1.0, 0.5}), 0.3, [] { return 0.0; }), 0);
}

TEST(BoltzmannSelection, RejectsBadInput) {
  auto half = [] { return 0.5; };
  EXPECT_THROW(boltzmannSelect(Eigen::VectorXd(), 1.0, half), std::invalid_argument);
  EXPECT_THROW(boltzmannSelect(vec({0.0, NAN}), 1.0, half), std::invalid_argument);
  EXPECT_THROW(boltzmannSelect(vec({0.0, 1.0}), NAN, half), std::invalid_argument);
  Eigen::VectorXd p;
  EXPECT_THROW(boltzmannProbabilities(vec({NAN}), 1.0, p), std::invalid_argument);
}

}  // namespace
}  // namespace skygraph::fa
