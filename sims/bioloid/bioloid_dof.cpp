#include "sims/bioloid/bioloid_dof.h"

#include <string>

#include "sims/bioloid/spider_model.h"

namespace skygraph {

Eigen::MatrixXd BioloidDoFNode::fiveDofCoupling() {
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(bioloid::kJointCount, 5);
  // Rows are q1..q18; a group's left joints +u, its right joints -u.
  const int groups[5][4] = {
      {1, 2, 0, 0}, {3, 4, 5, 6}, {7, 8, 0, 0}, {9, 10, 11, 12}, {15, 16, 0, 0}};
  for (int g = 0; g < 5; ++g)
    for (int q : groups[g])
      if (q > 0) C(q - 1, g) = q % 2 == 1 ? 1.0 : -1.0;
  return C;
}

std::vector<ConfigProblem> BioloidDoFNode::configure() {
  if (dof() == 5) {
    C_U_ = fiveDofCoupling();
  } else if (dof() == 18) {
    C_U_ = Eigen::MatrixXd::Identity(bioloid::kJointCount, bioloid::kJointCount);
  } else {
    return {{"dof", "is " + std::to_string(dof()) +
                        "; the King Spider's configurations are 5 "
                        "(section 2.4.3) and 18"}};
  }
  n_d_ = static_cast<int>(C_U_.cols());
  // The representative of a group is its first joint, read with the group's sign.
  C_q_ = Eigen::MatrixXd::Zero(n_d_, bioloid::kJointCount);
  for (int g = 0; g < n_d_; ++g)
    for (int j = 0; j < bioloid::kJointCount; ++j)
      if (C_U_(j, g) != 0) {
        C_q_(g, j) = C_U_(j, g);
        break;
      }
  joint_angles.setMeaning("BioloidDoF joint angles, " + std::to_string(n_d_) + "-DoF");
  q_ = Eigen::VectorXd::Zero(n_d_);
  u_w_ = Eigen::VectorXd::Zero(bioloid::kJointCount);
  return {};
}

const Eigen::VectorXd& BioloidDoFNode::angles() {
  const Eigen::VectorXd& w = whole_angles.get();
  if (w.size() != bioloid::kJointCount)
    fail("whole_angles has " + std::to_string(w.size()) + " values, not the Bioloid's 18");
  q_.noalias() = C_q_ * w;
  return q_;
}

const Eigen::VectorXd& BioloidDoFNode::wholeCommand() {
  if (!command.linked()) {
    u_w_.setZero();
    return u_w_;
  }
  const Eigen::VectorXd& u = command.get();
  // Before the first action the command is empty: an empty command passes on, the pose holds.
  if (u.size() == 0) {
    u_w_.resize(0);
    return u_w_;
  }
  if (u.size() != n_d_)
    fail("command has " + std::to_string(u.size()) + " values, but the configuration has " +
         std::to_string(n_d_) + " reduced joints");
  u_w_.noalias() = C_U_ * u;
  return u_w_;
}

}  // namespace skygraph
