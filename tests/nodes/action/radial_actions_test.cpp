#include "nodes/action/radial_actions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace skygraph::action {
namespace {

constexpr double kEps = 1e-12;

TEST(RadialActions, FourDirectionsExactly) {
  const RadialActions r4(4);
  ASSERT_EQ(r4.size(), 4);
  EXPECT_EQ(r4.dir(0), Eigen::Vector2d(0.0, 1.0));
  EXPECT_EQ(r4.dir(1), Eigen::Vector2d(-1.0, 0.0));
  EXPECT_EQ(r4.dir(2), Eigen::Vector2d(0.0, -1.0));
  EXPECT_EQ(r4.dir(3), Eigen::Vector2d(1.0, 0.0));
}

TEST(RadialActions, OtherCountsFollowEq418) {
  const RadialActions r8(8);
  const double h = std::sqrt(0.5);
  EXPECT_NEAR(r8.dir(1).x(), -h, kEps);
  EXPECT_NEAR(r8.dir(1).y(), h, kEps);
  EXPECT_NEAR(r8.dir(5).x(), h, kEps);
  EXPECT_NEAR(r8.dir(5).y(), -h, kEps);
  const RadialActions r3(3);
  EXPECT_NEAR(r3.dir(1).x(), -std::sqrt(3.0) / 2, kEps);
  EXPECT_NEAR(r3.dir(1).y(), -0.5, kEps);
  const RadialActions r64(64);
  for (Eigen::Index a = 0; a < r64.size(); ++a) {
    const double angle = a * 2 * std::numbers::pi / 64;
    EXPECT_NEAR(r64.dir(a).x(), -std::sin(angle), kEps);
    EXPECT_NEAR(r64.dir(a).y(), std::cos(angle), kEps);
  }
}

TEST(RadialActions, CommandIsUmaxAlongTheDirection) {
  const RadialActions r4(4);
  EXPECT_NEAR(r4.command(1).x(), -0.03, kEps);  // eq. 4.19 with u_max = 0.03
  EXPECT_NEAR(r4.command(1).y(), 0.0, kEps);
  EXPECT_DOUBLE_EQ(r4.u_max(), 0.03);
  EXPECT_DOUBLE_EQ(r4.duration(), 0.1);
}

TEST(RadialActions, RefusesBadArguments) {
  EXPECT_THROW(RadialActions(0), std::invalid_argument);
  EXPECT_THROW(RadialActions(4, -0.1), std::invalid_argument);
  EXPECT_THROW(RadialActions(4, 0.03, 0.0), std::invalid_argument);
  const RadialActions r4(4);
  EXPECT_THROW(r4.dir(4), std::out_of_range);
  EXPECT_THROW(r4.dir(-1), std::out_of_range);
}

TEST(RadialWireFitting, WiresStartOnTheDirections) {
  const RadialWireFitting wf(8);
  const RadialActions r8(8);
  ASSERT_EQ(wf.size(), 8);
  for (Eigen::Index i = 0; i < wf.size(); ++i) EXPECT_EQ(wf.initialWire(i), r8.dir(i));
  EXPECT_DOUBLE_EQ(wf.duration(), 0.1);
  const Eigen::Vector2d u = wf.command(Eigen::Vector2d(0.5, -0.25));  // eq. 4.20
  EXPECT_NEAR(u.x(), 0.015, kEps);
  EXPECT_NEAR(u.y(), -0.0075, kEps);
}

TEST(RadialWireFitting, ConstraintKeepsAWireInItsSectorOfTheUnitDisk) {
  // WF4, wire 0 (dir (0, 1)) owns the quarter between the rays toward (+-1, 1).
  const RadialWireFitting wf(4);
  EXPECT_NEAR(wf.sector_half_angle(), std::numbers::pi / 4, kEps);
  Eigen::VectorXd U(2);

  U << 0.3, 0.5;  // inside: untouched
  wf.constrain(0, U);
  EXPECT_EQ(U, Eigen::Vector2d(0.3, 0.5));

  U << 1.0, 0.2;  // beyond the right edge: projected onto the ray (1, 1)
  wf.constrain(0, U);
  EXPECT_NEAR(U(0), 0.6, kEps);
  EXPECT_NEAR(U(1), 0.6, kEps);

  U << 0.0, 2.0;  // too long: cut to the input limit |U| = 1
  wf.constrain(0, U);
  EXPECT_NEAR(U(0), 0.0, kEps);
  EXPECT_NEAR(U(1), 1.0, kEps);

  U << 3.0, 0.2;  // both: onto the edge, then to the unit circle
  wf.constrain(0, U);
  EXPECT_NEAR(U(0), std::sqrt(0.5), kEps);
  EXPECT_NEAR(U(1), std::sqrt(0.5), kEps);

  U << 0.0, -1.0;  // pointing away from both edges: the apex
  wf.constrain(0, U);
  EXPECT_NEAR(U(0), 0.0, kEps);
  EXPECT_NEAR(U(1), 0.0, kEps);

  U << -0.1, -0.9;  // wire 2 (dir (0, -1)) leaves its own direction alone
  wf.constrain(2, U);
  EXPECT_NEAR(U(0), -0.1, kEps);
  EXPECT_NEAR(U(1), -0.9, kEps);

  Eigen::VectorXd wrong(3);
  EXPECT_THROW(wf.constrain(0, wrong), std::invalid_argument);
}

}  // namespace
}  // namespace skygraph::action
