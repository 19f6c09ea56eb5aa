#include "nodes/action/grid_actions.h"

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>

#include "nodes/action/bftrans.h"

namespace skygraph::action {
namespace {

constexpr double kEps = 1e-12;
constexpr double kDphi = std::numbers::pi / 12;

TEST(GridActions, SizeIsNgridToTheND) {
  EXPECT_EQ(GridActions(2, 3).size(), 9);
  // Table 4.1: Grid3 and Grid5 for 3 DoF, Grid3 for 7 DoF, Grid5 for 5 DoF.
  EXPECT_EQ(GridActions(3, 3).size(), 27);
  EXPECT_EQ(GridActions(3, 5).size(), 125);
  EXPECT_EQ(GridActions(7, 3).size(), 2187);
  EXPECT_EQ(GridActions(5, 5).size(), 3125);
}

TEST(GridActions, TwoJointsThreeLevelsByHand) {
  const GridActions grid(2, 3);
  const double expected[9][2] = {{-kDphi, -kDphi}, {0, -kDphi}, {kDphi, -kDphi},
                                 {-kDphi, 0},      {0, 0},      {kDphi, 0},
                                 {-kDphi, kDphi},  {0, kDphi},  {kDphi, kDphi}};
  for (Eigen::Index a = 0; a < grid.size(); ++a) {
    const Eigen::VectorXd dq = grid.dq(a);
    ASSERT_EQ(dq.size(), 2);
    EXPECT_NEAR(dq(0), expected[a][0], kEps) << "a = " << a;
    EXPECT_NEAR(dq(1), expected[a][1], kEps) << "a = " << a;
  }
}

TEST(GridActions, FiveLevelsReachTwoSteps) {
  const GridActions grid(1, 5);
  for (Eigen::Index a = 0; a < 5; ++a) {
    EXPECT_NEAR(grid.dq(a)(0), static_cast<double>(a - 2) * kDphi, kEps);
  }
}

TEST(GridActions, ReferenceAndPdCommand) {
  const GridActions grid(2, 3);
  const Eigen::Vector2d q(0.1, -0.2);
  Eigen::VectorXd q_d(2);
  grid.reference(5, q, q_d);  // Delta q = (dphi, 0), eq. 4.28
  EXPECT_NEAR(q_d(0), 0.1 + kDphi, kEps);
  EXPECT_NEAR(q_d(1), -0.2, kEps);

  Eigen::VectorXd same = q;
  grid.reference(5, same, same);
  EXPECT_NEAR(same(0), 0.1 + kDphi, kEps);
  EXPECT_NEAR(same(1), -0.2, kEps);

  // Eq. 4.29 reduces to K_p Delta q - K_d C_d(x).
  Eigen::MatrixXd Cp = Eigen::MatrixXd::Zero(2, 4);
  Eigen::MatrixXd Cd = Eigen::MatrixXd::Zero(2, 4);
  Cp(0, 0) = Cp(1, 1) = 1.0;
  Cd(0, 2) = Cd(1, 3) = 1.0;
  const PDController pd(Cp, Cd, 5.0, 1.6);
  Eigen::VectorXd x(4);
  x << 0.1, -0.2, 1.0, 0.5;
  Eigen::VectorXd u(2);
  pd.command(x, q_d, u);
  EXPECT_NEAR(u(0), 5.0 * kDphi - 1.6, kEps);
  EXPECT_NEAR(u(1), -0.8, kEps);
}

TEST(GridActions, RefusesBadArguments) {
  EXPECT_THROW(GridActions(0, 3), std::invalid_argument);
  EXPECT_THROW(GridActions(2, 4), std::invalid_argument);
  EXPECT_THROW(GridActions(2, 0), std::invalid_argument);
  EXPECT_THROW(GridActions(2, 3, kDphi, 0.0), std::invalid_argument);
  EXPECT_THROW(GridActions(200, 5), std::invalid_argument);
  const GridActions grid(2, 3);
  EXPECT_THROW(grid.dq(9), std::out_of_range);
  EXPECT_THROW(grid.dq(-1), std::out_of_range);
  Eigen::VectorXd wrong(3);
  EXPECT_THROW(grid.dq(0, wrong), std::invalid_argument);
  EXPECT_DOUBLE_EQ(grid.duration(), 0.1);
}

}  // namespace
}  // namespace skygraph::action
