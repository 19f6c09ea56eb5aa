#include "sims/humanoid/dof_config.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sims/humanoid/humanoid_model.h"

namespace skygraph::humanoid {
namespace {

TEST(DoFConfig, EachConfigurationHasItsReducedJoints) {
  for (auto [dof, n_d] : {std::pair{3, 3}, {4, 4}, {5, 5}, {6, 6}, {7, 7}, {16, 16}}) {
    const Eigen::MatrixXd C = couplingMatrix(dofGroups(dof));
    EXPECT_EQ(C.rows(), kJointCount);
    EXPECT_EQ(C.cols(), n_d) << dof;
    EXPECT_TRUE(checkCouplingMatrix(C).empty()) << dof;
    // The reduction inverts the expansion: q_ND = C_q (C_U q_ND).
    EXPECT_TRUE((jointReduction(C) * C).isApprox(Eigen::MatrixXd::Identity(n_d, n_d)));
  }
  // 16-DoF fixes the head only.
  EXPECT_EQ(couplingMatrix(dofGroups(16)).row(0).norm(), 0.0);
  EXPECT_THROW(dofGroups(8), std::invalid_argument);
}

TEST(DoFConfig, ThesisCouplings) {
  const Eigen::MatrixXd C3 = couplingMatrix(dofGroups(3));
  for (int j : {1, 3, 4, 6}) EXPECT_EQ(C3(j, 0), 1.0) << j;
  for (int j : {8, 13}) EXPECT_EQ(C3(j, 1), 1.0) << j;
  // The ankles turn against the knees, so the feet stay parallel to the thighs.
  for (int j : {9, 14}) EXPECT_EQ(C3(j, 2), 1.0) << j;
  for (int j : {10, 15}) EXPECT_EQ(C3(j, 2), -1.0) << j;
  EXPECT_EQ(C3.cwiseAbs().sum(), 10.0);
  // One DoF per leg: hip and ankle with the command, the knee against it.
  const Eigen::MatrixXd C4 = couplingMatrix(dofGroups(4));
  for (int j : {8, 10}) EXPECT_EQ(C4(j, 2), 1.0) << j;
  for (int j : {13, 15}) EXPECT_EQ(C4(j, 3), 1.0) << j;
  EXPECT_EQ(C4(9, 2), -1.0);
  EXPECT_EQ(C4(14, 3), -1.0);
  // Mirrored roll joints move with opposite signs.
  const Eigen::MatrixXd C7 = couplingMatrix(dofGroups(7));
  EXPECT_EQ(C7(7, 5), 1.0);
  EXPECT_EQ(C7(12, 5), -1.0);
  EXPECT_EQ(C7(2, 6), 1.0);
  EXPECT_EQ(C7(5, 6), -1.0);
}

TEST(DoFConfig, StateOfEquation620) {
  const Eigen::MatrixXd C = couplingMatrix(dofGroups(5));
  const Eigen::MatrixXd X = stateReduction(C);
  ASSERT_EQ(X.rows(), 21);
  ASSERT_EQ(X.cols(), kStateDim);
  Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(kStateDim, 0.0, kStateDim - 1.0);
  const Eigen::VectorXd x = X * w;
  EXPECT_EQ(x[0], 2.0);  // c_0z; c_0x and c_0y are left out
  for (int i = 0; i < 4; ++i) EXPECT_EQ(x[1 + i], 3.0 + i);
  // q of group {1, 4}: the mean of joints 1 and 4 (whole-state entries 14 and 17).
  EXPECT_DOUBLE_EQ(x[5], (14.0 + 17.0) / 2);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(x[10 + i], 7.0 + i);   // velocity
  for (int i = 0; i < 3; ++i) EXPECT_EQ(x[13 + i], 10.0 + i);  // angular velocity
  EXPECT_DOUBLE_EQ(x[16], (31.0 + 34.0) / 2);                  // dq of group {1, 4}
  EXPECT_EQ(reducedAnglesAt(), 5);
  EXPECT_EQ(reducedVelocitiesAt(5), 16);
}

// SkyAI's convention: one joint per group. In 3-DoF the groups' first joints are q1 (arms), q8
// (hips) and q9 (knees); with the knee group's signs (+1, -1, +1, -1) q9 enters with +1.
TEST(DoFConfig, RepresentativeStateReadsTheFirstJointOfEachGroup) {
  const Eigen::MatrixXd C = couplingMatrix(dofGroups(3));
  const Eigen::MatrixXd X = stateReduction(C, StateConvention::representative);
  Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(kStateDim, 0.0, kStateDim - 1.0);
  const Eigen::VectorXd x = X * w;
  // Whole-state entries: joint angles from 13, joint velocities from 30.
  EXPECT_EQ(x[5], 13.0 + 1);
  EXPECT_EQ(x[6], 13.0 + 8);
  EXPECT_EQ(x[7], 13.0 + 9);
  EXPECT_EQ(x[11 + 3], 30.0 + 1);
  EXPECT_EQ(x[11 + 5], 30.0 + 9);
  // A group whose first joint has sign -1 reads it negated: the representative still inverts
  // the expansion, as the mean does.
  Eigen::MatrixXd Cneg = C;
  Cneg.col(2) *= -1;
  for (const Eigen::MatrixXd& c : {C, Cneg})
    EXPECT_TRUE((jointReduction(c, StateConvention::representative) * c)
                    .isApprox(Eigen::MatrixXd::Identity(3, 3)));
  EXPECT_EQ(jointReduction(Cneg, StateConvention::representative)(2, 9), -1.0);
  // An elbow held at its stop while the shoulder goes on: the representative follows the
  // shoulder, the mean moves half as far.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(kJointCount);
  q[1] = q[4] = 0.8;
  q[3] = q[6] = 0.5;
  EXPECT_DOUBLE_EQ((jointReduction(C, StateConvention::representative) * q)[0], 0.8);
  EXPECT_DOUBLE_EQ((jointReduction(C, StateConvention::mean) * q)[0], 0.65);
}

TEST(DoFConfig, BadCouplingMatricesAreNamed) {
  EXPECT_EQ(checkCouplingMatrix(Eigen::MatrixXd::Ones(16, 3)).front(),
            "C_U has 16 rows; it needs one per joint (17)");
  Eigen::MatrixXd two = couplingMatrix(dofGroups(3));
  two(8, 0) = 1.0;  // q8 in the arm group and the hip group
  EXPECT_EQ(checkCouplingMatrix(two).front(), "joint q8 is in two groups (columns 0 and 1)");
  Eigen::MatrixXd empty = Eigen::MatrixXd::Zero(17, 2);
  empty(3, 0) = 1.0;
  EXPECT_EQ(checkCouplingMatrix(empty).front(), "column 1 of C_U drives no joint");
  Eigen::MatrixXd nan = couplingMatrix(dofGroups(3));
  nan(0, 0) = std::nan("");
  EXPECT_EQ(checkCouplingMatrix(nan).front(), "C_U has a non-finite entry");
}

// humanoid01.md: check each coupling's signs against the model's axes, so that a symmetric
// command gives a symmetric pose. Left and right links mirror in y about the body's plane.
TEST(DoFConfig, SymmetricCommandGivesSymmetricPose) {
  const Eigen::MatrixXd C = couplingMatrix(dofGroups(7));
  Eigen::VectorXd u(7);
  u << 0.4, -0.3, 0.3, -0.4, 0.2, 0.15, -0.3;
  HumanoidModel m;
  m.setTargets(C * u);
  m.step(0.5);
  ASSERT_FALSE(m.unstable());
  const auto shapes = m.shapes();
  const double y0 = m.state()[1];
  const std::pair<int, int> mirror[] = {{2, 5}, {3, 6}, {4, 7}, {8, 13}, {9, 14},
                                        {10, 15}, {11, 16}, {12, 17}};
  double worst = 0;
  for (auto [l, r] : mirror) {
    const Eigen::Vector3d a = shapes[static_cast<size_t>(l)].position;
    const Eigen::Vector3d b = shapes[static_cast<size_t>(r)].position;
    worst = std::max({worst, std::abs(a.x() - b.x()), std::abs(a.z() - b.z()),
                      std::abs((a.y() - y0) + (b.y() - y0))});
  }
  // The pose moved (the joints are far from zero) and stayed mirrored to well under a mm.
  EXPECT_GT((shapes[4].position - HumanoidModel().shapes()[4].position).norm(), 0.01);
  EXPECT_LT(worst, 1e-3);
}

// How far (rad) the foot turned against the thigh of the same leg since the standing pose.
double footAgainstThigh(const HumanoidModel& m, int thigh, int foot) {
  static const auto stand = HumanoidModel().shapes();
  const auto now = m.shapes();
  const auto rel = [](const std::vector<Shape>& s, int a, int b) {
    return Eigen::Matrix3d(s[static_cast<size_t>(a)].rotation.transpose() *
                           s[static_cast<size_t>(b)].rotation);
  };
  const Eigen::Matrix3d change = rel(stand, thigh, foot).transpose() * rel(now, thigh, foot);
  return std::acos(std::clamp((change.trace() - 1.0) / 2.0, -1.0, 1.0));
}

TEST(DoFConfig, ThreeDofKneeGroupKeepsTheFeetParallelToTheThighs) {
  // The sign of the ankles in the knee group is right for this model's joint axes: the foot
  // turns against the thigh by the sum of the knee and ankle angles, so with the ankles against
  // the knees it keeps its place up to the servos' tracking error, and with the ankles' sign
  // flipped it turns by twice the bend. Measured at a 0.5 rad bend after 0.5 s: 0.145 rad
  // (q9 -0.461, q10 0.606, the loaded ankle past its target) against 1.078 rad.
  for (double sign : {-1.0, 1.0}) {
    Eigen::MatrixXd C = couplingMatrix(dofGroups(3));
    C(10, 2) *= sign;
    C(15, 2) *= sign;
    HumanoidModel m;
    m.setTargets(C * Eigen::Vector3d(0.0, 0.0, -0.5));
    m.step(0.5);
    ASSERT_FALSE(m.unstable());
    const Eigen::VectorXd q = m.jointAngles();
    EXPECT_GT(std::abs(q[9]), 0.3) << "the knees bent";
    const double left = footAgainstThigh(m, 9, 12), right = footAgainstThigh(m, 14, 17);
    EXPECT_NEAR(left, std::abs(q[9] + q[10]), 0.01);
    EXPECT_NEAR(right, std::abs(q[14] + q[15]), 0.01);
    if (sign > 0) {
      EXPECT_LT(left, 0.25);
      EXPECT_LT(right, 0.25);
    } else {
      EXPECT_GT(left, 0.8);
    }
  }
}

}  // namespace
}  // namespace skygraph::humanoid
