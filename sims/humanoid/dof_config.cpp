#include "sims/humanoid/dof_config.h"

#include <stdexcept>

#include "sims/humanoid/humanoid_model.h"

namespace skygraph::humanoid {

namespace {

JointGroup same(std::vector<int> joints) {
  return {joints, std::vector<double>(joints.size(), 1.0)};
}

// Roll joints (x axis) of the left and right side mirror each other (humanoid01.md: J2 against
// J5, J7 against J12), so a symmetric pair moves with opposite signs.
JointGroup mirrored(int a, int b) { return {{a, b}, {1.0, -1.0}}; }

JointGroup withSigns(std::vector<int> joints, std::vector<double> signs) {
  return {std::move(joints), std::move(signs)};
}

}  // namespace

std::vector<JointGroup> dofGroups(int dof) {
  switch (dof) {
    case 3:
      // The ankles turn against the knees so the feet stay parallel to the thighs (the signs
      // of the SkyAI benchmark's humanoid01 3-DoF command table).
      return {same({1, 3, 4, 6}), same({8, 13}), withSigns({9, 10, 14, 15}, {1, -1, 1, -1})};
    case 4:
      // One DoF per leg folds hip, knee and ankle together: the knee bends against the hip
      // (SkyAI's humanoid01 4-DoF table), so a positive command flexes the whole leg.
      return {same({1, 3}), same({4, 6}), withSigns({8, 9, 10}, {1, -1, 1}),
              withSigns({13, 14, 15}, {1, -1, 1})};
    case 5:
      return {same({1, 4}), same({3, 6}), same({8, 13}), same({9, 14}), same({10, 15})};
    case 6: {
      auto g = dofGroups(5);
      g.push_back(mirrored(7, 12));
      return g;
    }
    case 7: {
      auto g = dofGroups(6);
      g.push_back(mirrored(2, 5));
      return g;
    }
    case 16: {
      // Only the head (J0) is fixed.
      std::vector<JointGroup> g;
      for (int j = 1; j < kJointCount; ++j) g.push_back(same({j}));
      return g;
    }
    default:
      throw std::invalid_argument("no DoF configuration " + std::to_string(dof) +
                                  " (the thesis defines 3, 4, 5, 6, 7 and 16)");
  }
}

Eigen::MatrixXd couplingMatrix(const std::vector<JointGroup>& groups) {
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(kJointCount, static_cast<Eigen::Index>(groups.size()));
  for (size_t g = 0; g < groups.size(); ++g)
    for (size_t i = 0; i < groups[g].joints.size(); ++i)
      C(groups[g].joints[i], static_cast<Eigen::Index>(g)) = groups[g].signs[i];
  return C;
}

std::vector<std::string> checkCouplingMatrix(const Eigen::MatrixXd& C) {
  std::vector<std::string> problems;
  if (C.rows() != kJointCount) {
    problems.push_back("C_U has " + std::to_string(C.rows()) + " rows; it needs one per joint (" +
                       std::to_string(kJointCount) + ")");
    return problems;
  }
  if (C.cols() < 1) {
    problems.push_back("C_U has no columns: there would be no reduced joint");
    return problems;
  }
  if (!C.allFinite()) problems.push_back("C_U has a non-finite entry");
  for (Eigen::Index j = 0; j < C.rows(); ++j) {
    std::vector<Eigen::Index> in;
    for (Eigen::Index g = 0; g < C.cols(); ++g)
      if (C(j, g) != 0.0) in.push_back(g);
    if (in.size() > 1)
      problems.push_back("joint q" + std::to_string(j) + " is in two groups (columns " +
                         std::to_string(in[0]) + " and " + std::to_string(in[1]) + ")");
  }
  for (Eigen::Index g = 0; g < C.cols(); ++g)
    if ((C.col(g).array() != 0.0).count() == 0)
      problems.push_back("column " + std::to_string(g) + " of C_U drives no joint");
  return problems;
}

Eigen::MatrixXd jointReduction(const Eigen::MatrixXd& C, StateConvention convention) {
  if (convention == StateConvention::representative) {
    Eigen::MatrixXd R = Eigen::MatrixXd::Zero(C.cols(), C.rows());
    for (Eigen::Index g = 0; g < C.cols(); ++g)
      for (Eigen::Index j = 0; j < C.rows(); ++j)
        if (C(j, g) != 0.0) {
          R(g, j) = 1.0 / C(j, g);
          break;
        }
    return R;
  }
  // C^T C is diagonal for disjoint groups, so the pseudo-inverse is a scaled transpose.
  Eigen::MatrixXd R = C.transpose();
  for (Eigen::Index g = 0; g < C.cols(); ++g) R.row(g) /= C.col(g).squaredNorm();
  return R;
}

Eigen::MatrixXd stateReduction(const Eigen::MatrixXd& C, StateConvention convention) {
  const auto n = static_cast<int>(C.cols());
  const Eigen::MatrixXd Cq = jointReduction(C, convention);
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(reducedStateDim(n), kStateDim);
  X(0, whole::kPosition + 2) = 1.0;
  for (int i = 0; i < 4; ++i) X(1 + i, whole::kQuaternion + i) = 1.0;
  X.block(reducedAnglesAt(), whole::kJointAngles, n, kJointCount) = Cq;
  for (int i = 0; i < 3; ++i) X(5 + n + i, whole::kVelocity + i) = 1.0;
  for (int i = 0; i < 3; ++i) X(8 + n + i, whole::kAngularVelocity + i) = 1.0;
  X.block(reducedVelocitiesAt(n), whole::kJointVelocities, n, kJointCount) = Cq;
  return X;
}

}  // namespace skygraph::humanoid
