#include "nodes/action/bftrans.h"

#include <gtest/gtest.h>

#include "tests/support/vectors.h"

#include <cmath>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <vector>

namespace skygraph::action {
namespace {

constexpr double kEps = 1e-12;

using test::vec;

Eigen::MatrixXd mat2(double a, double b, double c, double d) {
  Eigen::MatrixXd m(2, 2);
  m << a, b, c, d;
  return m;
}

// Max-norm distances between centers: |0-1| = 1, |0-2| = 3, |1-2| = 2. BF 2's covariance has
// eigenvalues 9 and 1, so its d_min = 3 outweighs its nearest neighbour at 2.
std::vector<bf::Gaussian> threeBfs() {
  return {{vec({0.0, 0.0}), mat2(0.01, 0.0, 0.0, 0.01)},
          {vec({1.0, 0.5}), mat2(0.01, 0.0, 0.0, 0.01)},
          {vec({3.0, 0.0}), mat2(5.0, 4.0, 4.0, 5.0)}};
}

Eigen::MatrixXd identity2() {
  return Eigen::MatrixXd::Identity(2, 2);
}
Eigen::MatrixXd zero2() {
  return Eigen::MatrixXd::Zero(2, 2);
}

BFTrans maze2dLike(double F_abbrev = 1.0) {
  return BFTrans(threeBfs(), identity2(), zero2(), F_abbrev);
}

void expectVecNear(const Eigen::VectorXd& actual, const Eigen::VectorXd& expected, double tol) {
  ASSERT_EQ(actual.size(), expected.size());
  for (Eigen::Index i = 0; i < actual.size(); ++i) {
    EXPECT_NEAR(actual(i), expected(i), tol) << "component " << i;
  }
}

TEST(BFTrans, NearestBfDistanceByHand) {
  const BFTrans t = maze2dLike();
  ASSERT_EQ(t.size(), 3);
  EXPECT_NEAR(t.d_n()(0), 1.0, kEps);
  EXPECT_NEAR(t.d_n()(1), 1.0, kEps);
  EXPECT_NEAR(t.d_n()(2), 3.0, 1e-9);  // d_min: sqrt of the largest eigenvalue 9
  expectVecNear(t.q_center(1), vec({1.0, 0.5}), 0.0);
}

TEST(BFTrans, NearestBfDistanceInAProjectedQ) {
  // Q = first coordinate: centers 0, 1, 3 and Sigma_k^Q = Sigma_k(0, 0).
  Eigen::MatrixXd Cp(1, 2);
  Cp << 1.0, 0.0;
  const BFTrans t(threeBfs(), Cp, Eigen::MatrixXd::Zero(1, 2));
  EXPECT_EQ(t.qDimension(), 1);
  EXPECT_NEAR(t.d_n()(0), 1.0, kEps);
  EXPECT_NEAR(t.d_n()(1), 1.0, kEps);
  EXPECT_NEAR(t.d_n()(2), std::sqrt(5.0), kEps);  // d_min beats the neighbour at 2
}

TEST(BFTrans, DminCoversCoincidentAndLoneBfs) {
  const bf::Gaussian g{vec({0.5, 0.5}), mat2(0.04, 0.0, 0.0, 0.01)};
  const BFTrans twins({g, g}, identity2(), zero2());
  EXPECT_NEAR(twins.d_n()(0), 0.2, kEps);
  EXPECT_NEAR(twins.d_n()(1), 0.2, kEps);
  const BFTrans lone({g}, identity2(), zero2());
  EXPECT_NEAR(lone.d_n()(0), 0.2, kEps);
}

TEST(BFTrans, IntervalFromFactorIsMaxNormScaled) {
  BFTrans t = maze2dLike();
  const Eigen::VectorXd phi = vec({1.0, 0.0, 0.0});
  t.start(vec({0.0, 0.0}), phi, 0.5, vec({2.0, -1.0}));
  EXPECT_NEAR(t.T_f(), 1.0, kEps);  // eq. 4.3: 0.5 * max(|2|, |-1|)
  t.start(vec({1.0, 1.0}), phi, 0.2, vec({-2.0, 2.0}));
  EXPECT_NEAR(t.T_f(), 0.6, kEps);  // 0.2 * max(|-3|, |1|)
}

TEST(BFTrans, CubicMeetsTheBoundaryConditions) {
  BFTrans t = maze2dLike();
  const Eigen::VectorXd q0 = vec({0.0, 0.0});
  const Eigen::VectorXd q_trg = vec({2.0, -1.0});
  t.start(q0, vec({1.0, 0.0, 0.0}), 0.5, q_trg);
  const double T_f = t.T_f();
  ASSERT_NEAR(T_f, 1.0, kEps);

  expectVecNear(t.reference(0.0), q0, kEps);
  expectVecNear(t.reference(T_f), q_trg, kEps);
  // q^d = q0 + (q_trg - q0)(1 - (1 - s)^3): 0.875 and 0.578125 of the way at s = 1/2, 1/4.
  expectVecNear(t.reference(0.5), vec({1.75, -0.875}), kEps);
  expectVecNear(t.reference(0.25), vec({1.15625, -0.578125}), kEps);
  // Past T_f the reference rests at the target; before 0 it is the start.
  expectVecNear(t.reference(3.0), q_trg, kEps);
  expectVecNear(t.reference(-1.0), q0, kEps);

  // For a cubic, four samples give the derivatives exactly (Newton's backward differences).
  const double h = T_f / 4.0;
  const Eigen::VectorXd p0 = t.reference(T_f);
  const Eigen::VectorXd p1 = t.reference(T_f - h);
  const Eigen::VectorXd p2 = t.reference(T_f - 2 * h);
  const Eigen::VectorXd p3 = t.reference(T_f - 3 * h);
  const Eigen::VectorXd d1 = p0 - p1;
  const Eigen::VectorXd d2 = p0 - 2 * p1 + p2;
  const Eigen::VectorXd d3 = p0 - 3 * p1 + 3 * p2 - p3;
  expectVecNear((d1 + d2 / 2 + d3 / 3) / h, vec({0.0, 0.0}), 1e-9);  // velocity at T_f
  expectVecNear((d2 + d3) / (h * h), vec({0.0, 0.0}), 1e-9);         // acceleration at T_f

  // The start is not at rest: velocity 3 (q_trg - q0) / T_f, acceleration -6 (q_trg - q0) / T_f^2.
  const Eigen::VectorXd f0 = t.reference(0.0);
  const Eigen::VectorXd f1 = t.reference(h);
  const Eigen::VectorXd f2 = t.reference(2 * h);
  const Eigen::VectorXd f3 = t.reference(3 * h);
  const Eigen::VectorXd e1 = f1 - f0;
  const Eigen::VectorXd e2 = f2 - 2 * f1 + f0;
  const Eigen::VectorXd e3 = f3 - 3 * f2 + 3 * f1 - f0;
  expectVecNear((e1 - e2 / 2 + e3 / 3) / h, vec({6.0, -3.0}), 1e-9);
  expectVecNear((e2 - e3) / (h * h), vec({-12.0, 6.0}), 1e-9);
}

TEST(BFTrans, ReferenceIntoCallersVector) {
  BFTrans t = maze2dLike();
  t.start(vec({0.0, 0.0}), vec({1.0, 0.0, 0.0}), 0.5, vec({2.0, -1.0}));
  Eigen::VectorXd q_d(2);
  t.reference(0.5, q_d);
  expectVecNear(q_d, vec({1.75, -0.875}), kEps);
  Eigen::VectorXd wrong(3);
  EXPECT_THROW(t.reference(0.5, wrong), std::invalid_argument);
}

TEST(BFTrans, AbbreviatesWhenTheTargetIsBeyondTheNearestBf) {
  BFTrans t = maze2dLike();
  // D_n = 1 * 0.5 + 1 * 0.25 + 3 * 0.25 = 1.5 (eq. 4.7) < |q_trg - q|_inf = 2.
  const Eigen::VectorXd phi = vec({0.5, 0.25, 0.25});
  t.start(vec({0.0, 0.0}), phi, 0.5, vec({2.0, -1.0}));
  EXPECT_NEAR(t.D_n(), 1.5, kEps);
  EXPECT_NEAR(t.T_f(), 1.0, kEps);
  EXPECT_NEAR(t.T_n(), 0.75, kEps);  // eq. 4.8: 1 * 1.5 / 2 * T_f
  EXPECT_DOUBLE_EQ(t.duration(), t.T_n());

  BFTrans half = maze2dLike(0.5);
  half.start(vec({0.0, 0.0}), phi, 0.5, vec({2.0, -1.0}));
  EXPECT_NEAR(half.T_n(), 0.375, kEps);

  // F_abbrev = 2 would give 1.5 T_f; T_n never exceeds T_f.
  BFTrans wide = maze2dLike(2.0);
  wide.start(vec({0.0, 0.0}), phi, 0.5, vec({2.0, -1.0}));
  EXPECT_NEAR(wide.T_n(), 1.0, kEps);
}

TEST(BFTrans, KeepsTheWholeTrajectoryWhenTheTargetIsNear) {
  BFTrans t = maze2dLike();
  const Eigen::VectorXd phi = vec({0.5, 0.25, 0.25});  // D_n = 1.5
  t.start(vec({0.0, 0.0}), phi, 0.5, vec({1.0, 0.5}));
  EXPECT_NEAR(t.T_f(), 0.5, kEps);
  EXPECT_NEAR(t.T_n(), 0.5, kEps);
  // D_n equal to the distance is the "otherwise" branch too.
  t.start(vec({0.0, 0.0}), phi, 0.5, vec({1.5, 0.0}));
  EXPECT_NEAR(t.T_n(), t.T_f(), kEps);
}

TEST(BFTrans, FinishesOnTheControlStepThatReachesT_n) {
  BFTrans t = maze2dLike();
  t.start(vec({0.0, 0.0}), vec({0.5, 0.25, 0.25}), 0.5, vec({2.0, -1.0}));
  ASSERT_NEAR(t.T_n(), 0.75, kEps);
  const double dt = 0.01;
  int steps = 0;
  double t_a = 0.0;
  do {
    ++steps;
    t_a += dt;
  } while (!t.finished(t_a) && steps < 1000);
  EXPECT_EQ(steps, 75);
}

TEST(BFTrans, TargetAtTheStartEndsAfterOneControlStep) {
  BFTrans t = maze2dLike();
  const Eigen::VectorXd q = vec({0.3, -0.2});
  t.start(q, vec({0.5, 0.25, 0.25}), 0.5, q);
  EXPECT_EQ(t.T_f(), 0.0);
  EXPECT_EQ(t.T_n(), 0.0);
  expectVecNear(t.reference(0.0), q, 0.0);
  expectVecNear(t.reference(0.01), q, 0.0);
  int steps = 0;
  double t_a = 0.0;
  do {
    ++steps;
    t_a += 0.01;
  } while (!t.finished(t_a) && steps < 1000);
  EXPECT_EQ(steps, 1);
}

TEST(BFTrans, RefusesBadActions) {
  BFTrans t = maze2dLike();
  const Eigen::VectorXd x = vec({0.0, 0.0});
  const Eigen::VectorXd phi = vec({1.0, 0.0, 0.0});
  const Eigen::VectorXd q = vec({1.0, 0.0});
  EXPECT_THROW(t.reference(0.0), std::logic_error);
  EXPECT_THROW(t.start(x, phi, 0.0, q), std::invalid_argument);
  EXPECT_THROW(t.start(x, phi, -0.3, q), std::invalid_argument);
  EXPECT_THROW(t.start(x, phi, std::numeric_limits<double>::quiet_NaN(), q), std::invalid_argument);
  EXPECT_THROW(t.start(x, vec({1.0, 0.0}), 0.3, q), std::invalid_argument);
  EXPECT_THROW(t.start(x, phi, 0.3, vec({1.0})), std::invalid_argument);
  EXPECT_THROW(t.start(vec({0.0, std::numeric_limits<double>::infinity()}), phi, 0.3, q),
               std::invalid_argument);
}

TEST(BFTrans, RefusesBadConstruction) {
  EXPECT_THROW(BFTrans({}, identity2(), zero2()), std::invalid_argument);
  EXPECT_THROW(BFTrans(threeBfs(), Eigen::MatrixXd::Identity(2, 3), Eigen::MatrixXd::Zero(2, 3)),
               std::invalid_argument);
  EXPECT_THROW(BFTrans(threeBfs(), identity2(), Eigen::MatrixXd::Zero(1, 2)),
               std::invalid_argument);
  EXPECT_THROW(BFTrans(threeBfs(), identity2(), zero2(), 0.0), std::invalid_argument);
  auto singular = threeBfs();
  singular[0].sigma.setZero();
  EXPECT_THROW(BFTrans(singular, identity2(), zero2()), std::invalid_argument);
}

TEST(Maze2dCtrl, CommandIsTheDisplacementToTheNextReference) {
  const DisplacementController ctrl(identity2());
  Eigen::VectorXd u(2);
  ctrl.command(vec({0.2, -0.1}), vec({0.25, 0.0}), u);  // eq. 4.14
  expectVecNear(u, vec({0.05, 0.1}), kEps);
}

TEST(Maze2dCtrl, FollowsTheBftransReference) {
  BFTrans t = maze2dLike();
  const DisplacementController ctrl(identity2());
  const double dt = 0.01;
  Eigen::VectorXd x = vec({0.0, 0.0});
  t.start(x, vec({1.0, 0.0, 0.0}), 0.5, vec({2.0, -1.0}));
  Eigen::VectorXd u(2);
  double t_a = 0.0;
  do {
    // Maze2D's input is the state change in one step, so with no wind x tracks q^d exactly.
    ctrl.command(x, t.reference(t_a + dt), u);
    x += u;
    t_a += dt;
    expectVecNear(x, t.reference(t_a), 1e-12);
  } while (!t.finished(t_a));
  // D_n = d_n(0) = 1 against a distance of 2 halves the trajectory: it stops at s = 1/2.
  EXPECT_NEAR(t_a, 0.5, 1e-9);
  expectVecNear(x, vec({1.75, -0.875}), 1e-12);
}

TEST(PDController, HumanoidCommandByHand) {
  // x = (q1, q2, dq1, dq2): C_p picks the angles (eq. 4.21), C_d the velocities (eq. 4.22).
  Eigen::MatrixXd Cp = Eigen::MatrixXd::Zero(2, 4);
  Eigen::MatrixXd Cd = Eigen::MatrixXd::Zero(2, 4);
  Cp(0, 0) = Cp(1, 1) = 1.0;
  Cd(0, 2) = Cd(1, 3) = 1.0;
  const PDController pd(Cp, Cd, 5.0, 1.6);
  Eigen::VectorXd u(2);
  pd.command(vec({0.1, -0.2, 1.0, 0.5}), vec({0.3, 0.0}), u);
  // 5 (0.2, 0.2) - 1.6 (1.0, 0.5), eq. 4.23.
  expectVecNear(u, vec({-0.6, 0.2}), kEps);
  EXPECT_THROW(pd.command(vec({0.1, -0.2}), vec({0.3, 0.0}), u), std::invalid_argument);
  EXPECT_THROW(PDController(Cp, Eigen::MatrixXd::Zero(2, 3), 5.0, 1.6), std::invalid_argument);
}

}  // namespace
}  // namespace skygraph::action
