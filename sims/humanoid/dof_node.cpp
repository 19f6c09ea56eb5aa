#include "sims/humanoid/dof_node.h"

#include <stdexcept>

#include "sims/humanoid/dof_config.h"
#include "sims/humanoid/humanoid_model.h"

namespace skygraph {

std::vector<ConfigProblem> HumanoidDoFNode::configure() {
  if (coupling().size() > 0) {
    std::vector<ConfigProblem> problems;
    for (const std::string& p : humanoid::checkCouplingMatrix(coupling()))
      problems.push_back({"coupling", p});
    if (!problems.empty()) return problems;
    C_U_ = coupling();
  } else {
    try {
      C_U_ = humanoid::couplingMatrix(humanoid::dofGroups(dof()));
    } catch (const std::invalid_argument& e) {
      return {{"dof", e.what()}};
    }
  }
  n_d_ = static_cast<int>(C_U_.cols());
  const auto convention = state_convention() == "representative"
                              ? humanoid::StateConvention::representative
                              : humanoid::StateConvention::mean;
  C_X_ = humanoid::stateReduction(C_U_, convention);
  C_q_ = humanoid::jointReduction(C_U_, convention);
  // Recorded by the BF files made over these outputs, so a file for another configuration or
  // convention is refused (NGnet's bf_file).
  const std::string config = coupling().size() > 0 ? "a coupling matrix of " + std::to_string(n_d_) + " groups"
                                                    : std::to_string(dof()) + "-DoF";
  const std::string how = config + ", state_convention " + state_convention();
  state.setMeaning("HumanoidDoF state (eq. 6.20), " + how);
  joint_angles.setMeaning("HumanoidDoF joint angles, " + how);
  joint_velocities.setMeaning("HumanoidDoF joint velocities, " + how);
  x_ = Eigen::VectorXd::Zero(C_X_.rows());
  q_ = dq_ = Eigen::VectorXd::Zero(n_d_);
  u_w_ = Eigen::VectorXd::Zero(humanoid::kJointCount);
  return {};
}

void HumanoidDoFNode::reset() {
  if (whole_state.linked()) wholeState();
}

const Eigen::VectorXd& HumanoidDoFNode::wholeState() {
  const Eigen::VectorXd& w = whole_state.get();
  if (w.size() != humanoid::kStateDim)
    fail("whole_state has " + std::to_string(w.size()) + " values, not the Humanoid's " +
         std::to_string(humanoid::kStateDim));
  return w;
}

const Eigen::VectorXd& HumanoidDoFNode::reducedState() {
  x_.noalias() = C_X_ * wholeState();
  return x_;
}

const Eigen::VectorXd& HumanoidDoFNode::angles() {
  q_.noalias() = C_q_ * wholeState().segment(humanoid::whole::kJointAngles, humanoid::kJointCount);
  return q_;
}

const Eigen::VectorXd& HumanoidDoFNode::velocities() {
  dq_.noalias() =
      C_q_ * wholeState().segment(humanoid::whole::kJointVelocities, humanoid::kJointCount);
  return dq_;
}

const Eigen::VectorXd& HumanoidDoFNode::wholeCommand() {
  if (!command.linked()) {
    u_w_.setZero();
    return u_w_;
  }
  const Eigen::VectorXd& u = command.get();
  // An action node sends an empty command before its first action: hold every joint at 0.
  if (u.size() == 0) {
    u_w_.setZero();
    return u_w_;
  }
  if (u.size() != n_d_)
    fail("command has " + std::to_string(u.size()) + " values, but the configuration has " +
         std::to_string(n_d_) + " reduced joints");
  u_w_.noalias() = C_U_ * u;
  return u_w_;
}

}  // namespace skygraph
