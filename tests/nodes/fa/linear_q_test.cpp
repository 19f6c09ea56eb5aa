#include "nodes/fa/linear_q.h"

#include <gtest/gtest.h>

#include "tests/support/vectors.h"

#include <cstdlib>
#include <initializer_list>
#include <stdexcept>

#include "nodes/bf/ngnet.h"

namespace skygraph::fa {
namespace {

constexpr double kEps = 1e-12;

using test::vec;

TEST(LinearQ, StartsAtZeroWithTheThesisLayout) {
  LinearQ q(3, 2);
  EXPECT_EQ(q.featureSize(), 3);
  EXPECT_EQ(q.parameterSize(), 6);
  EXPECT_EQ(q.choiceCount(), 2);
  EXPECT_TRUE(q.isLinear());
  EXPECT_TRUE(q.parameters().isZero());
  q.parameters() << 1, 2, 3, 4, 5, 6;
  EXPECT_TRUE(q.actionParameters(0).isApprox(vec({1, 2, 3})));
  EXPECT_TRUE(q.actionParameters(1).isApprox(vec({4, 5, 6})));
}

TEST(LinearQ, ValuesByHand) {
  LinearQ q(3, 2);
  q.parameters() << 1, 2, 3, -1, 0.5, 2;
  const Eigen::VectorXd phi = vec({0.2, 0.3, 0.5});
  // theta_0 . phi = 0.2 + 0.6 + 1.5; theta_1 . phi = -0.2 + 0.15 + 1.0
  EXPECT_NEAR(q.value(phi, {0}), 2.3, kEps);
  EXPECT_NEAR(q.value(phi, {1}), 0.95, kEps);
  EXPECT_NEAR(q.maxValue(phi), 2.3, kEps);
  Eigen::VectorXd values;
  q.choiceValues(phi, values);
  ASSERT_EQ(values.size(), 2);
  EXPECT_NEAR(values(0), 2.3, kEps);
  EXPECT_NEAR(values(1), 0.95, kEps);
}

TEST(LinearQ, GradientIsPhiInTheActionsBlockOnly) {
  LinearQ q(3, 3);
  q.parameters().setRandom();
  const Eigen::VectorXd phi = vec({0.2, 0.3, 0.5});
  Eigen::VectorXd target = Eigen::VectorXd::Constant(9, 7.0);
  q.addGradient(phi, {1}, 2.0, target);
  const Eigen::VectorXd expected = vec({7, 7, 7, 7.4, 7.6, 8, 7, 7, 7});
  EXPECT_TRUE(target.isApprox(expected, kEps)) << target.transpose();
}

// phi of eq. 2.4 and Q = theta_a . phi worked by hand at one point, for two BFs of different
// widths: mu_0 = (0, 0), Sigma_0 = 0.25 I and mu_1 = (1, 0), Sigma_1 = I, at x = (0.25, 0).
//   G_0 = det(Sigma_0)^(-1/2) exp(-0.5 * 0.0625 / 0.25) = 4 exp(-0.125)
//   G_1 = exp(-0.5 * 0.5625) = exp(-0.28125)
//   phi_0 = 4 / (4 + exp(-0.15625)) = 4 / 4.8553453273 = 0.823834296091, phi_1 = 0.176165703909
// With theta_0 = (1, -2) and theta_1 = (0.5, 3): Q_0 = phi_0 - 2 phi_1 = 0.471502888272,
// Q_1 = 0.5 phi_0 + 3 phi_1 = 0.940414259773.
TEST(LinearQ, OverNGnetFeaturesByHand) {
  const bf::NGnet net({{vec({0, 0}), Eigen::Matrix2d::Identity() * 0.25},
                       {vec({1, 0}), Eigen::Matrix2d::Identity()}});
  Eigen::VectorXd phi;
  net.features(vec({0.25, 0}), phi);
  ASSERT_EQ(phi.size(), 2);
  EXPECT_NEAR(phi(0), 0.823834296091, 1e-11);
  EXPECT_NEAR(phi(1), 0.176165703909, 1e-11);
  LinearQ q(2, 2);
  q.parameters() << 1, -2, 0.5, 3;
  EXPECT_NEAR(q.value(phi, {0}), 0.471502888272, 1e-11);
  EXPECT_NEAR(q.value(phi, {1}), 0.940414259773, 1e-11);
  EXPECT_NEAR(q.maxValue(phi), 0.940414259773, 1e-11);
}

TEST(LinearQ, RejectsBadSizesAndActions) {
  EXPECT_THROW(LinearQ(0, 2), std::invalid_argument);
  EXPECT_THROW(LinearQ(2, 0), std::invalid_argument);
  LinearQ q(2, 2);
  Eigen::VectorXd target = Eigen::VectorXd::Zero(4);
  EXPECT_THROW(q.value(vec({1, 2, 3}), {0}), std::invalid_argument);
  EXPECT_THROW(q.value(vec({1, 2}), {2}), std::out_of_range);
  EXPECT_THROW(q.value(vec({1, 2}), {-1}), std::out_of_range);
  Eigen::VectorXd short_target = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(q.addGradient(vec({1, 2}), {0}, 1.0, short_target), std::invalid_argument);
}


}  // namespace
}  // namespace skygraph::fa
