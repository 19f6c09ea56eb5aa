#pragma once

#include "engine/core/module.h"
#include "engine/core/registry.h"

namespace skygraph {

// The reduced DoF configuration of BioloidML (section 2.4.3) between the Bioloid and a learner:
// the 5-DoF couplings of SkyAI's King Spider (ks1.agent), u_w = C_U u and q_ND read off one
// representative joint per group (q1, q3, q7, q9, q15), as SkyAI's SensingAngleIndexes.
class BioloidDoFNode final : public Module {
 public:
  static NodeInfo info() {
    return {"BioloidDoF", "sim",
            "The 5-DoF configuration of thesis section 2.4.3: {q1, q2}, {q3..q6}, {q7, q8}, "
            "{q9..q12} and {q15, q16} coupled with bilateral symmetry (q2 = -q1, q3 = -q4 = q5 = "
            "-q6, ...), q13 = q14 = q17 = q18 = 0. `joint_angles` is q_ND, each group's first "
            "joint (q1, q3, q7, q9, q15, as SkyAI reads them); `whole_command` is C_U times the "
            "reduced `command`, for the Bioloid's command. dof 18 passes every joint through."};
  }

  Param<int> dof{
      this, "dof", 5, "5 (the thesis's configuration) or 18 (every joint its own).", {.min = 1}};

  InPort<Eigen::VectorXd> whole_angles{this, "whole_angles", "The Bioloid's 18 joint angles."};
  InPort<Eigen::VectorXd> command{
      this, "command", "The reduced command u (N_D values).", {.required = false}};
  OutPort<Eigen::VectorXd> joint_angles{this, "joint_angles", &BioloidDoFNode::angles,
                                        "q_ND, the reduced joint angles."};
  OutPort<Eigen::VectorXd> whole_command{this, "whole_command", &BioloidDoFNode::wholeCommand,
                                         "u_w = C_U u, 18 goal angles for the Bioloid."};
  OutPort<int> size{this, "size", &n_d_, "N_D, the number of reduced joints."};

  std::vector<ConfigProblem> configure() override;

  const Eigen::MatrixXd& C_U() const { return C_U_; }
  const Eigen::MatrixXd& C_q() const { return C_q_; }
  // SkyAI's C_U of the 5-DoF King Spider (18 x 5).
  static Eigen::MatrixXd fiveDofCoupling();

 private:
  const Eigen::VectorXd& angles();
  const Eigen::VectorXd& wholeCommand();

  Eigen::MatrixXd C_U_, C_q_;
  int n_d_ = 0;
  Eigen::VectorXd q_, u_w_;
};

}  // namespace skygraph
