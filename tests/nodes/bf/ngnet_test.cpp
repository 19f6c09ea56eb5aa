#include "nodes/bf/ngnet.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <initializer_list>
#include <memory>
#include <random>
#include <stdexcept>

namespace skygraph::bf {
namespace {

constexpr double kEps = 1e-12;

Gaussian gaussian1d(double mu, double variance) {
  return {Eigen::VectorXd::Constant(1, mu), Eigen::MatrixXd::Constant(1, 1, variance)};
}

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double e : v) x(i++) = e;
  return x;
}

UniformSource seeded(unsigned seed) {
  auto engine = std::make_shared<std::mt19937>(seed);
  return [engine] { return std::uniform_real_distribution<double>(0.0, 1.0)(*engine); };
}

bool mentions(const std::vector<std::string>& problems, const std::string& a,
              const std::string& b) {
  for (const auto& p : problems) {
    if (p.find(a) != std::string::npos && p.find(b) != std::string::npos) return true;
  }
  return false;
}

TEST(NGnet, TwoBfsInOneDimensionByHand) {
  const NGnet net({gaussian1d(0.0, 1.0), gaussian1d(1.0, 1.0)});
  Eigen::VectorXd phi;
  net.features(vec({0.5}), phi);
  ASSERT_EQ(phi.size(), 2);
  EXPECT_NEAR(phi(0), 0.5, kEps);
  EXPECT_NEAR(phi(1), 0.5, kEps);
  // G1 = e^0, G2 = e^{-1/2}: phi1 = 1 / (1 + e^{-1/2}).
  net.features(vec({0.0}), phi);
  EXPECT_NEAR(phi(0), 0.6224593312018546, kEps);
  EXPECT_NEAR(phi(1), 0.3775406687981454, kEps);
}

TEST(NGnet, UnequalVariancesUseTheGaussianNormalizer) {
  const NGnet net({gaussian1d(0.0, 1.0), gaussian1d(1.0, 4.0)});
  Eigen::VectorXd phi;
  // G1 = 1 * e^0, G2 = (1/2) e^{-1/8}: phi1 = 1 / (1 + e^{-1/8} / 2).
  net.features(vec({0.0}), phi);
  EXPECT_NEAR(phi(0), 0.6938428964855772, kEps);
  EXPECT_NEAR(phi(1), 0.30615710351442293, kEps);
}

TEST(NGnet, FeaturesSumToOne) {
  const NGnet net(gridAllocation(maze2dGrid(), maze2dGridNoise(), seeded(7)));
  ASSERT_EQ(net.size(), 64);
  Eigen::VectorXd phi;
  for (const Eigen::VectorXd& x : {vec({-0.8, 0.1}), vec({0.75, 0.0}), vec({0.0, 0.0}),
                                   vec({1.0, -1.0}), vec({0.33, -0.71})}) {
    net.features(x, phi);
    EXPECT_NEAR(phi.sum(), 1.0, 1e-12);
    EXPECT_GE(phi.minCoeff(), 0.0);
  }
}

TEST(NGnet, FarAwayStaysFinite) {
  const NGnet grid(gridAllocation(maze2dGrid()));
  Eigen::VectorXd phi;
  for (const Eigen::VectorXd& x :
       {vec({1e3, 1e3}), vec({-1e6, 5.0}), vec({1e200, 1e200}), vec({-1e308, 1e308})}) {
    grid.features(x, phi);
    ASSERT_TRUE(phi.allFinite()) << x.transpose();
    EXPECT_NEAR(phi.sum(), 1.0, 1e-12) << x.transpose();
  }
  // Equal covariances: all weight goes to the corner BF at (1.1, 1.1), the last one.
  grid.features(vec({1e3, 1e3}), phi);
  EXPECT_NEAR(phi(63), 1.0, 1e-12);

  const NGnet two({gaussian1d(0.0, 1.0), gaussian1d(1.0, 1.0)});
  two.features(vec({-1e300}), phi);
  EXPECT_NEAR(phi(0), 1.0, kEps);
  EXPECT_NEAR(phi(1), 0.0, kEps);
  // With unequal variances the wider Gaussian wins far away.
  const NGnet wide({gaussian1d(0.0, 1.0), gaussian1d(1.0, 4.0)});
  wide.features(vec({1e3}), phi);
  EXPECT_NEAR(phi(1), 1.0, kEps);
}

TEST(NGnet, NonFiniteInputGivesNaN) {
  const NGnet net({gaussian1d(0.0, 1.0), gaussian1d(1.0, 1.0)});
  Eigen::VectorXd phi;
  net.features(vec({std::nan("")}), phi);
  EXPECT_TRUE(std::isnan(phi(0)));
}

TEST(NGnet, ResizesPhiAndChecksDimension) {
  const NGnet net({gaussian1d(0.0, 1.0), gaussian1d(1.0, 1.0)});
  Eigen::VectorXd phi = Eigen::VectorXd::Zero(5);
  net.features(vec({0.5}), phi);
  EXPECT_EQ(phi.size(), 2);
  EXPECT_THROW(net.features(vec({0.5, 0.5}), phi), std::invalid_argument);
}

TEST(NGnetValidate, ReportsSingularCovarianceWithIndex) {
  std::vector<Gaussian> bfs = gridAllocation(maze2dGrid());
  bfs[2].sigma << 1.0, 1.0, 1.0, 1.0;
  const auto problems = validate(bfs);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_TRUE(mentions(problems, "BF 2:", "singular")) << problems[0];
  EXPECT_THROW(NGnet{bfs}, std::invalid_argument);
}

TEST(NGnetValidate, ReportsNonPositiveDefiniteCovarianceWithIndex) {
  std::vector<Gaussian> bfs = gridAllocation(maze2dGrid());
  bfs[1].sigma << 1.0, 0.0, 0.0, -1.0;
  bfs[5].sigma = Eigen::MatrixXd::Zero(2, 2);
  const auto problems = validate(bfs);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_TRUE(mentions(problems, "BF 1:", "not positive definite"));
  EXPECT_TRUE(mentions(problems, "BF 5:", "singular"));
}

TEST(NGnetValidate, ReportsShapeProblems) {
  std::vector<Gaussian> bfs = {gaussian1d(0.0, 1.0),
                               {vec({0.0, 1.0}), Eigen::MatrixXd::Identity(2, 2)}};
  EXPECT_TRUE(mentions(validate(bfs), "BF 1:", "dimension"));
  EXPECT_FALSE(validate({}).empty());
  Gaussian asym{vec({0.0, 0.0}), Eigen::MatrixXd::Identity(2, 2)};
  asym.sigma(0, 1) = 0.5;
  EXPECT_TRUE(mentions(validate({asym}), "BF 0:", "not symmetric"));
}

TEST(GridAllocation, CentersAndSpacingRule) {
  GridSpec spec;
  spec.min = vec({0.0, -1.0});
  spec.max = vec({1.0, 1.0});
  spec.count = {3, 2};
  const auto bfs = gridAllocation(spec);
  ASSERT_EQ(bfs.size(), 6u);
  // The first dimension runs fastest.
  const double expected[6][2] = {{0.0, -1.0}, {0.5, -1.0}, {1.0, -1.0},
                                 {0.0, 1.0},  {0.5, 1.0},  {1.0, 1.0}};
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR(bfs[k].mu(0), expected[k][0], kEps) << k;
    EXPECT_NEAR(bfs[k].mu(1), expected[k][1], kEps) << k;
    // sd = 0.75 * spacing / 2: 0.1875 for spacing 0.5, 0.75 for spacing 2.
    EXPECT_NEAR(bfs[k].sigma(0, 0), 0.03515625, kEps) << k;
    EXPECT_NEAR(bfs[k].sigma(1, 1), 0.5625, kEps) << k;
    EXPECT_NEAR(bfs[k].sigma(0, 1), 0.0, kEps) << k;
  }
}

TEST(GridAllocation, SinglePointSitsAtTheMidpoint) {
  GridSpec spec;
  spec.min = vec({-1.0});
  spec.max = vec({3.0});
  spec.count = {1};
  const auto bfs = gridAllocation(spec);
  ASSERT_EQ(bfs.size(), 1u);
  EXPECT_NEAR(bfs[0].mu(0), 1.0, kEps);
  EXPECT_NEAR(bfs[0].sigma(0, 0), 1.5 * 1.5, kEps);
}

TEST(GridAllocation, RejectsBadSpecs) {
  GridSpec spec;
  spec.min = vec({0.0});
  spec.max = vec({1.0});
  spec.count = {0};
  EXPECT_THROW(gridAllocation(spec), std::invalid_argument);
  spec.count = {2, 2};
  EXPECT_THROW(gridAllocation(spec), std::invalid_argument);
  spec.count = {2};
  spec.max = vec({-1.0});
  EXPECT_THROW(gridAllocation(spec), std::invalid_argument);
}

TEST(GridAllocation, Maze2dDefault) {
  const auto bfs = gridAllocation(maze2dGrid());
  ASSERT_EQ(bfs.size(), 64u);
  EXPECT_NEAR(bfs.front().mu(0), -1.1, kEps);
  EXPECT_NEAR(bfs.front().mu(1), -1.1, kEps);
  EXPECT_NEAR(bfs.back().mu(0), 1.1, kEps);
  EXPECT_NEAR(bfs.back().mu(1), 1.1, kEps);
  EXPECT_NEAR(bfs[1].mu(0), -1.1 + 2.2 / 7.0, kEps);
  EXPECT_TRUE(bfs[0].sigma.isApprox(0.01 * Eigen::MatrixXd::Identity(2, 2)));
}

TEST(GridAllocation, NoiseFollowsTheUniformSource) {
  GridSpec spec = maze2dGrid();
  // Every draw is 0.75, so every noise term is +half_width / 2.
  const auto bfs = gridAllocation(spec, GridNoise{0.05, 50.0, 45.0}, [] { return 0.75; });
  const Eigen::MatrixXd precision = bfs[0].sigma.inverse();
  EXPECT_NEAR(bfs[0].mu(0), -1.1 + 0.025, kEps);
  EXPECT_NEAR(bfs[0].mu(1), -1.1 + 0.025, kEps);
  EXPECT_NEAR(precision(0, 0), 125.0, 1e-9);
  EXPECT_NEAR(precision(1, 1), 125.0, 1e-9);
  EXPECT_NEAR(precision(0, 1), 22.5, 1e-9);
  EXPECT_NEAR(precision(1, 0), 22.5, 1e-9);
}

TEST(GridAllocation, Maze2dNoiseStaysValidAndBounded) {
  const auto grid = gridAllocation(maze2dGrid());
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const auto bfs = gridAllocation(maze2dGrid(), maze2dGridNoise(), seeded(seed));
    ASSERT_TRUE(validate(bfs).empty()) << seed;
    for (std::size_t k = 0; k < bfs.size(); ++k) {
      EXPECT_LE((bfs[k].mu - grid[k].mu).cwiseAbs().maxCoeff(), 0.05) << k;
      const Eigen::MatrixXd p = bfs[k].sigma.inverse();
      EXPECT_GE(p.diagonal().minCoeff(), 50.0 - 1e-9);
      EXPECT_LE(p.diagonal().maxCoeff(), 150.0 + 1e-9);
      EXPECT_LE(std::abs(p(0, 1)), 45.0 + 1e-9);
    }
  }
}

}  // namespace
}  // namespace skygraph::bf
