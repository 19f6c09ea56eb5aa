#include "nodes/action/dcob.h"

#include <gtest/gtest.h>

#include "tests/support/vectors.h"

#include <initializer_list>
#include <stdexcept>
#include <vector>

namespace skygraph::action {
namespace {

constexpr double kEps = 1e-12;

using test::vec;

// Centers (0, 0), (1, 0.5), (3, 0); d_n = (1, 1, 3).
BFTrans threeBfTrans() {
  const Eigen::MatrixXd small = 0.01 * Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd wide(2, 2);
  wide << 5.0, 4.0, 4.0, 5.0;
  return BFTrans({{vec({0.0, 0.0}), small}, {vec({1.0, 0.5}), small}, {vec({3.0, 0.0}), wide}},
                 Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(2, 2));
}

void expectVecNear(const Eigen::VectorXd& actual, const Eigen::VectorXd& expected, double tol) {
  ASSERT_EQ(actual.size(), expected.size());
  for (Eigen::Index i = 0; i < actual.size(); ++i) {
    EXPECT_NEAR(actual(i), expected(i), tol) << "component " << i;
  }
}

TEST(DCOB, SizeIsIntervalsTimesBfs) {
  const BFTrans t = threeBfTrans();
  EXPECT_EQ(DCOB({0.1, 0.3}, t).size(), 6);
  // Maze2D: |K| = 64, I = {0.3} (eq. 4.15).
  const BFTrans maze(bf::gridAllocation(bf::maze2dGrid()), Eigen::MatrixXd::Identity(2, 2),
                     Eigen::MatrixXd::Zero(2, 2));
  EXPECT_EQ(DCOB({0.3}, maze).size(), 64);
}

TEST(DCOB, IntervalFactorRunsFastest) {
  const DCOB dcob({0.1, 0.3}, threeBfTrans());
  const std::vector<DcobAction> expected = {{0, 0}, {1, 0}, {0, 1}, {1, 1}, {0, 2}, {1, 2}};
  for (Eigen::Index a = 0; a < dcob.size(); ++a) {
    const DcobAction got = dcob.action(a);
    EXPECT_EQ(got.m, expected[static_cast<std::size_t>(a)].m) << "a = " << a;
    EXPECT_EQ(got.k, expected[static_cast<std::size_t>(a)].k) << "a = " << a;
    EXPECT_EQ(dcob.index(got), a);
  }
  EXPECT_DOUBLE_EQ(dcob.interval_factor(3), 0.3);
  EXPECT_DOUBLE_EQ(dcob.interval_factor(4), 0.1);
  expectVecNear(dcob.target(3), vec({1.0, 0.5}), 0.0);
  expectVecNear(dcob.target(4), vec({3.0, 0.0}), 0.0);
}

TEST(DCOB, RefusesOutOfRange) {
  const DCOB dcob({0.1, 0.3}, threeBfTrans());
  EXPECT_THROW(dcob.action(-1), std::out_of_range);
  EXPECT_THROW(dcob.action(6), std::out_of_range);
  EXPECT_THROW(dcob.target(6), std::out_of_range);
  EXPECT_THROW(dcob.index({2, 0}), std::out_of_range);
  EXPECT_THROW(dcob.index({0, 3}), std::out_of_range);
  EXPECT_THROW(DCOB({}, threeBfTrans()), std::invalid_argument);
  EXPECT_THROW(DCOB({0.1, 0.0}, threeBfTrans()), std::invalid_argument);
}

TEST(DCOB, StartsBftransTowardTheTargetCenter) {
  BFTrans t = threeBfTrans();
  const DCOB dcob({0.1, 0.3}, t);
  dcob.start(3, vec({0.0, 0.0}), vec({1.0, 0.0, 0.0}), t);  // (g, k) = (0.3, 1), algorithm 2
  EXPECT_NEAR(t.T_f(), 0.3, kEps);                          // 0.3 * |(1, 0.5)|_inf
  expectVecNear(t.reference(t.T_f()), vec({1.0, 0.5}), kEps);
}

TEST(WFDCOB, WiresFollowDcobOrderAndStartAtTheirActions) {
  const WFDCOB wf({{0.1, 0.5}, {0.2, 0.3}}, threeBfTrans());
  EXPECT_EQ(wf.size(), 6);
  EXPECT_EQ(wf.dimension(), 3);
  EXPECT_EQ(wf.wire(3).m, 1);
  EXPECT_EQ(wf.wire(3).k, 1);
  Eigen::VectorXd U(3);
  wf.initialize(3, U);  // eq. 4.10
  expectVecNear(U, vec({0.25, 1.0, 0.5}), kEps);
  wf.initialize(4, U);
  expectVecNear(U, vec({0.3, 3.0, 0.0}), kEps);
}

TEST(WFDCOB, ClampsTheIntervalFactor) {
  const WFDCOB wf({{0.1, 0.5}, {0.2, 0.3}}, threeBfTrans());
  Eigen::VectorXd U = vec({0.05, 1.0, 0.5});
  wf.constrain(3, U);
  EXPECT_DOUBLE_EQ(U(0), 0.2);
  U(0) = 0.9;
  wf.constrain(3, U);
  EXPECT_DOUBLE_EQ(U(0), 0.3);
  U(0) = 0.27;
  wf.constrain(3, U);
  EXPECT_DOUBLE_EQ(U(0), 0.27);
}

TEST(WFDCOB, ProjectsTheTargetBackOntoTheMaxNormBall) {
  // Wire 3 aims at BF 1: center (1, 0.5), radius d_n(1) = 1.
  const WFDCOB wf({{0.1, 0.5}, {0.2, 0.3}}, threeBfTrans());
  Eigen::VectorXd U = vec({0.25, 4.0, 0.5});
  wf.constrain(3, U);
  expectVecNear(U, vec({0.25, 2.0, 0.5}), kEps);

  // Offset (2, -4) has max norm 4: scaled by 1/4 to (0.5, -1), on the boundary.
  U = vec({0.25, 3.0, -3.5});
  wf.constrain(3, U);
  expectVecNear(U, vec({0.25, 1.5, -0.5}), kEps);
  EXPECT_NEAR((U.tail(2) - vec({1.0, 0.5})).lpNorm<Eigen::Infinity>(), 1.0, kEps);
}

TEST(WFDCOB, LeavesATargetInsideTheBall) {
  const WFDCOB wf({{0.1, 0.5}, {0.2, 0.3}}, threeBfTrans());
  Eigen::VectorXd U = vec({0.25, 1.5, 0.9});
  wf.constrain(3, U);
  expectVecNear(U, vec({0.25, 1.5, 0.9}), 0.0);
  // The corner offset (1, 1) has Euclidean length sqrt(2) but max norm 1: eq. 4.11 keeps it.
  U = vec({0.25, 2.0, 1.5});
  wf.constrain(3, U);
  expectVecNear(U, vec({0.25, 2.0, 1.5}), 0.0);
}

TEST(WFDCOB, StartsBftransWithTheWireAction) {
  BFTrans t = threeBfTrans();
  const Eigen::VectorXd U = vec({0.4, 3.0, 0.0});
  WFDCOB::start(U, vec({1.0, 0.0}), vec({0.0, 1.0, 0.0}), t);
  EXPECT_NEAR(t.T_f(), 0.8, kEps);  // 0.4 * |(2, 0)|_inf
}

TEST(WFDCOB, RefusesBadRangesAndSizes) {
  EXPECT_THROW(WFDCOB({}, threeBfTrans()), std::invalid_argument);
  EXPECT_THROW(WFDCOB({{0.3, 0.2}}, threeBfTrans()), std::invalid_argument);
  EXPECT_THROW(WFDCOB({{0.0, 0.2}}, threeBfTrans()), std::invalid_argument);
  const WFDCOB wf({{0.1, 0.5}}, threeBfTrans());
  Eigen::VectorXd U(2);
  EXPECT_THROW(wf.initialize(0, U), std::invalid_argument);
  U.resize(3);
  EXPECT_THROW(wf.constrain(3, U), std::out_of_range);
}

}  // namespace
}  // namespace skygraph::action
