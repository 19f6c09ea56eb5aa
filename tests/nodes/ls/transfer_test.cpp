#include "nodes/ls/transfer.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <stdexcept>

#include "sims/humanoid/dof_config.h"

namespace skygraph::ls {
namespace {

using humanoid::couplingMatrix;
using humanoid::dofGroups;
using humanoid::jointReduction;
using humanoid::StateConvention;

Eigen::MatrixXd C(int dof) { return couplingMatrix(dofGroups(dof)); }

std::vector<std::string> names(const std::vector<FreeingDirection>& d) {
  std::vector<std::string> out;
  for (const auto& x : d) out.push_back(x.src + "->" + x.dest);
  return out;
}

// The thesis's figure 6.2 is not in our copy; the directions follow from the couplings
// (sims/humanoid/dof_config.cpp). By hand: 3-DoF's arm group {1,3,4,6} is 5-DoF's {1,4} + {3,6},
// its hips {8,13} are 5-DoF's, and its knee-ankle group (+9, -10, +14, -15) is 5-DoF's {9,14}
// minus {10,15}: 3 -> 5, and so 3 -> 6, 7 and 16 (which keep 5-DoF's groups). 4-DoF's legs fold
// hip, knee and ankle (8, 9, 10), which only 16-DoF has apart: 4 -> 16 alone, and nothing frees
// to 4 (3-DoF's hips {8,13} are not a 4-DoF command). 5 -> 6 -> 7 add the hip rolls and the
// shoulder rolls.
TEST(LsFreeing, TheDirectionsFollowFromTheCouplingsAndIncludeTableSixOnes) {
  std::vector<std::pair<std::string, Eigen::MatrixXd>> couplings;
  for (int dof : {3, 4, 5, 6, 7, 16}) couplings.emplace_back(std::to_string(dof), C(dof));
  const auto dirs = names(freeingDirections(couplings));
  EXPECT_EQ(dirs, (std::vector<std::string>{"3->5", "3->6", "3->7", "3->16", "4->16", "5->6",
                                             "5->7", "5->16", "6->7", "6->16", "7->16"}));
  // Table 6.1's procedures use these four.
  for (const char* d : {"3->5", "3->16", "5->6", "5->16"})
    EXPECT_NE(std::find(dirs.begin(), dirs.end(), d), dirs.end()) << d;
}

// Freeing a 3-DoF module to 5-DoF. By hand, with C_5's columns orthogonal of squared norm 2,
// D_U = C_5^# C_3 maps (arms a, hips b, knees c) to (a, a, b, c, -c).
TEST(LsFreeing, OneThreeToFiveFreeingMapsCentersCovariancesAndWiresByHand) {
  Eigen::MatrixXd D_U_hand(5, 3);
  D_U_hand << 1, 0, 0,  //
      1, 0, 0,          //
      0, 1, 0,          //
      0, 0, 1,          //
      0, 0, -1;
  const Eigen::MatrixXd D_U = commandFreeing(C(3), C(5));
  EXPECT_LT((D_U - D_U_hand).norm(), 1e-12);
  // Joint-angle states: dest reads, from the whole-body angles C_3 x, the same (a, a, b, c, -c)
  // with either state convention.
  for (auto conv : {StateConvention::representative, StateConvention::mean})
    EXPECT_LT((stateFreeing(jointReduction(C(5), conv), C(3)) - D_U_hand).norm(), 1e-12);

  bf::Gaussian g;
  g.mu = Eigen::Vector3d(0.5, -0.2, 1.0);
  g.sigma = Eigen::Vector3d(0.1, 0.2, 0.3).asDiagonal();
  const Eigen::MatrixXd freed = 0.05 * Eigen::MatrixXd::Identity(5, 5);
  const auto out = freeBFs({g}, D_U_hand, freed);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_LT((out[0].mu - (Eigen::VectorXd(5) << 0.5, 0.5, -0.2, 1.0, -1.0).finished()).norm(),
            1e-12);  // eq. 6.15
  // Eq. 6.16 plus the freed directions (1,-1,0,0,0)/sqrt2 and (0,0,0,1,1)/sqrt2 at 0.05:
  // P 0.05 I P = 0.025 [[1,-1],[-1,1]] on q1,q3 and on the knee-ankle pair.
  Eigen::MatrixXd S(5, 5);
  S << 0.125, 0.075, 0, 0, 0,  //
      0.075, 0.125, 0, 0, 0,   //
      0, 0, 0.2, 0, 0,         //
      0, 0, 0, 0.325, -0.275,  //
      0, 0, 0, -0.275, 0.325;
  EXPECT_LT((out[0].sigma - S).norm(), 1e-12);
  EXPECT_TRUE(bf::validate(out).empty());
  // On the states 3-DoF reaches, the Mahalanobis distance, so the BF's value, is the source's.
  const Eigen::Vector3d x(0.1, 0.4, -0.3);
  const Eigen::Vector3d dx = x - g.mu;
  const Eigen::VectorXd dy = D_U_hand * x - out[0].mu;
  EXPECT_NEAR(dy.dot(out[0].sigma.ldlt().solve(dy)), dx.dot(g.sigma.ldlt().solve(dx)), 1e-10);

  // Eqs. 6.17-6.19: theta and g copied, q_trg mapped.
  WirePolicy w;
  w.theta = {Eigen::Vector2d(1.5, -0.5)};
  w.U = {Eigen::Vector4d(0.15, 0.5, -0.2, 1.0)};
  const WirePolicy f = freeWires(w, D_U_hand);
  EXPECT_EQ(f.theta[0], w.theta[0]);
  EXPECT_LT((f.U[0] - (Eigen::VectorXd(6) << 0.15, 0.5, 0.5, -0.2, 1.0, -1.0).finished()).norm(),
            1e-12);
  EXPECT_THROW(freeWires({{}, {Eigen::Vector3d(0.1, 0, 0)}}, D_U_hand), std::invalid_argument);
  EXPECT_THROW(freeBFs({g}, D_U_hand, Eigen::MatrixXd::Identity(3, 3)), std::invalid_argument);
}

TEST(LsAccelerating, IntervalsAndTheirRangesShrinkByFAccel) {
  WirePolicy w;
  w.theta = {Eigen::Vector2d(1.0, 2.0)};
  w.U = {Eigen::Vector3d(0.2, 0.3, -0.4)};
  const WirePolicy a = accelerate(w, 0.95);  // eqs. 6.8-6.10
  EXPECT_EQ(a.theta[0], w.theta[0]);
  EXPECT_DOUBLE_EQ(a.U[0][0], 0.19);
  EXPECT_DOUBLE_EQ(a.U[0][1], 0.3);
  EXPECT_DOUBLE_EQ(a.U[0][2], -0.4);
  const auto r = accelerate(std::vector<action::IntervalRange>{{0.05, 0.1}, {0.2, 0.3}}, 0.95);
  EXPECT_DOUBLE_EQ(r[0].g_s, 0.0475);  // eqs. 6.11-6.12
  EXPECT_DOUBLE_EQ(r[0].g_e, 0.095);
  EXPECT_DOUBLE_EQ(r[1].g_s, 0.19);
  EXPECT_DOUBLE_EQ(r[1].g_e, 0.285);
  EXPECT_THROW(accelerate(w, 1.0), std::invalid_argument);
  EXPECT_THROW(accelerate(w, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace skygraph::ls
