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

TEST(LinearQ, OverNGnetFeatures) {
  const bf::NGnet net(bf::gridAllocation(bf::maze2dGrid()));
  LinearQ q(net.size(), 4);
  q.parameters().setLinSpaced(-1.0, 1.0);
  Eigen::VectorXd phi;
  net.features(vec({0.3, -0.4}), phi);
  const Eigen::Index k = net.size();
  for (int a = 0; a < 4; ++a)
    EXPECT_NEAR(q.value(phi, {a}), q.parameters().segment(a * k, k).dot(phi), kEps);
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
