#include "nodes/ls/reward_statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "nodes/ls/ucb_boltzmann.h"

namespace skygraph::ls {
namespace {

TEST(RewardStatistics, EquationsSixOneAndSixTwoByHand) {
  RewardStatistics s;
  s.update(10.0, 0.05);
  // R-bar = 0.05 * 10 = 0.5, R^2-bar = 0.05 * 100 = 5, sigma = sqrt(5 - 0.25).
  EXPECT_DOUBLE_EQ(s.mean, 0.5);
  EXPECT_DOUBLE_EQ(s.mean_square, 5.0);
  EXPECT_DOUBLE_EQ(s.sigma(), std::sqrt(4.75));
  EXPECT_DOUBLE_EQ(s.sigma_max, std::sqrt(4.75));
  s.update(20.0, 0.05);
  // R-bar = 1 + 0.95 * 0.5 = 1.475, R^2-bar = 20 + 0.95 * 5 = 24.75.
  EXPECT_DOUBLE_EQ(s.mean, 1.475);
  EXPECT_DOUBLE_EQ(s.mean_square, 24.75);
  const double sigma = std::sqrt(24.75 - 1.475 * 1.475);
  EXPECT_NEAR(s.sigma(), sigma, 1e-12);
  EXPECT_NEAR(s.sigma_max, sigma, 1e-12);
  EXPECT_NEAR(s.ucb(2.0), 1.475 + 2.0 * sigma, 1e-12);  // eq. 6.3
}

TEST(RewardStatistics, TheMaximumDeviationStaysWhenTheDeviationFalls) {
  RewardStatistics s;
  s.update(10.0, 0.5);  // mean 5, square 50: sigma 5
  EXPECT_DOUBLE_EQ(s.sigma_max, 5.0);
  for (int i = 0; i < 60; ++i) s.update(10.0, 0.5);  // mean and square converge to 10 and 100
  EXPECT_LT(s.sigma(), 1e-3);
  EXPECT_DOUBLE_EQ(s.sigma_max, 5.0);
  EXPECT_TRUE(s.converged(0.2));
}

TEST(RewardStatistics, AModuleNeverObservedToVaryIsNotConverged) {
  RewardStatistics s;  // a new scratch module: all zero
  EXPECT_FALSE(s.converged(0.2));
  s.sigma_max = 4.0;
  s.mean = 1.0;
  s.mean_square = 1.0 + 0.9 * 0.9;  // sigma 0.9: 0.225 of the maximum
  EXPECT_FALSE(s.converged(0.2));
  EXPECT_TRUE(s.converged(0.25));
}

TEST(RewardStatistics, PerformanceIsTheRewardPerSecond) {
  EXPECT_DOUBLE_EQ(episodePerformance(50.0, 20.0), 2.5);
  EXPECT_DOUBLE_EQ(episodePerformance(-3.0, 0.0), 0.0);
}

TEST(RewardStatistics, BadUpdatesAreRefused) {
  RewardStatistics s;
  EXPECT_THROW(s.update(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(s.update(1.0, 1.5), std::invalid_argument);
  EXPECT_THROW(s.update(std::numeric_limits<double>::quiet_NaN(), 0.05), std::invalid_argument);
  EXPECT_DOUBLE_EQ(s.mean, 0.0);
}

RewardStatistics stats(double mean, double sigma) {
  RewardStatistics s;
  s.mean = mean;
  s.mean_square = sigma * sigma + mean * mean;
  return s;
}

// Three modules with R_UCB = 1, 2 and 3 (f_UCB 2): (mean 1, sigma 0), (0, 1), (2, 0.5).
TEST(UcbBoltzmann, ProbabilitiesOfThreeModulesByHand) {
  const std::vector<RewardStatistics> b = {stats(1.0, 0.0), stats(0.0, 1.0), stats(2.0, 0.5)};
  const Eigen::VectorXd ucb = upperBounds(b, 2.0);
  EXPECT_NEAR(ucb[0], 1.0, 1e-12);
  EXPECT_NEAR(ucb[1], 2.0, 1e-12);
  EXPECT_NEAR(ucb[2], 3.0, 1e-12);
  // tau_lsd = 20 at episode 0: pi = exp(R/20) / sum = e^.05, e^.1, e^.15 over their sum.
  EXPECT_DOUBLE_EQ(lsdTemperature(20.0, 0.004, 0), 20.0);
  Eigen::VectorXd p = ucbBoltzmannProbabilities(b, 2.0, lsdTemperature(20.0, 0.004, 0));
  EXPECT_NEAR(p[0], 0.3168124094855952, 1e-12);
  EXPECT_NEAR(p[1], 0.33305572906545156, 1e-12);
  EXPECT_NEAR(p[2], 0.3501318614489532, 1e-12);
  // tau 1: e^1, e^2, e^3 over their sum.
  p = ucbBoltzmannProbabilities(b, 2.0, 1.0);
  EXPECT_NEAR(p[0], 0.09003057317038046, 1e-12);
  EXPECT_NEAR(p[1], 0.24472847105479767, 1e-12);
  EXPECT_NEAR(p[2], 0.6652409557748219, 1e-12);
  // The draw walks the cumulative probabilities.
  EXPECT_EQ(ucbBoltzmannSelect(b, 2.0, 1.0, [] { return 0.08; }), 0);
  EXPECT_EQ(ucbBoltzmannSelect(b, 2.0, 1.0, [] { return 0.10; }), 1);
  EXPECT_EQ(ucbBoltzmannSelect(b, 2.0, 1.0, [] { return 0.34; }), 2);
  // The temperature decays: 20 exp(-0.004 * 500) = 20 / e^2.
  EXPECT_NEAR(lsdTemperature(20.0, 0.004, 500), 20.0 * std::exp(-2.0), 1e-12);
  EXPECT_THROW(ucbBoltzmannSelect({}, 2.0, 1.0, [] { return 0.5; }), std::invalid_argument);
}

}  // namespace
}  // namespace skygraph::ls
