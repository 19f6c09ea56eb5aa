#pragma once

#include "engine/core/module.h"
#include "engine/core/registry.h"

namespace skygraph {

// A reduced DoF configuration of section 2.4.2 between the Humanoid and a learner: it reduces
// the whole-body state (x = C_X x_w, eq. 6.20) and expands the reduced command (u_w = C_U u).
class HumanoidDoFNode final : public Module {
 public:
  static NodeInfo info() {
    return {"HumanoidDoF", "sim",
            "A DoF configuration of thesis section 2.4.2 (figure 2.4): `dof` picks 3, 4, 5, 6, 7 "
            "or 16 with the thesis's joint couplings, or give `coupling`, your own C_U (17 rows, "
            "one column per reduced joint, one nonzero per joint at most). `state` is eq. 6.20's "
            "x = (c_0z, quaternion, q_ND, velocity, angular velocity, dq_ND); `joint_angles` and "
            "`joint_velocities` are q_ND and dq_ND alone (the space the BFs of the -Grid and "
            "-SprDmp conditions live in); `whole_command` is C_U times the reduced `command`, "
            "for the Humanoid's command. Uncoupled joints get 0."};
  }

  Param<int> dof{this, "dof", 3, "The thesis's configuration: 3, 4, 5, 6, 7 or 16 (ignored when "
                 "`coupling` is given).", {.min = 1}};
  Param<Eigen::MatrixXd> coupling{this, "coupling", Eigen::MatrixXd(0, 0),
                                  "Own C_U (17 x N_D); empty: the one of `dof`."};
  Param<std::string> state_convention{
      this, "state_convention", "representative",
      "How a coupled group's angle is read: \"representative\", its first joint (SkyAI: q1 for "
      "the arms, q8 the hips, q9 the knees in 3-DoF), or \"mean\", the mean over its joints "
      "(C_U's pseudo-inverse), which stops following the others once one joint is at its stop.",
      {.choices = {"representative", "mean"}}};

  InPort<Eigen::VectorXd> whole_state{this, "whole_state", "The Humanoid's 47-value state."};
  InPort<Eigen::VectorXd> command{this, "command", "The reduced command u (N_D values).",
                                  {.required = false}};
  OutPort<Eigen::VectorXd> state{this, "state", &HumanoidDoFNode::reducedState,
                                 "x of eq. 6.20 (11 + 2 N_D values)."};
  OutPort<Eigen::VectorXd> joint_angles{this, "joint_angles", &HumanoidDoFNode::angles,
                                        "q_ND, the reduced joint angles."};
  OutPort<Eigen::VectorXd> joint_velocities{this, "joint_velocities", &HumanoidDoFNode::velocities,
                                            "dq_ND, the reduced joint velocities."};
  OutPort<Eigen::VectorXd> whole_command{this, "whole_command", &HumanoidDoFNode::wholeCommand,
                                         "u_w = C_U u for the Humanoid's `command`."};
  OutPort<int> size{this, "size", &n_d_, "N_D, the number of reduced joints."};
  // What LS fusion frees behaviors between (section 6.5.3): C_U, and how the angles are read.
  OutPort<Eigen::MatrixXd> coupling_matrix{this, "coupling_matrix", &C_U_,
                                           "C_U (17 x N_D): u_w = C_U u."};
  OutPort<Eigen::MatrixXd> angle_reduction{this, "angle_reduction", &C_q_,
                                           "C_q (N_D x 17): the reduced angles q_ND = C_q q."};

  std::vector<ConfigProblem> configure() override;
  void reset() override;

  const Eigen::MatrixXd& C_U() const { return C_U_; }
  const Eigen::MatrixXd& C_X() const { return C_X_; }

 private:
  const Eigen::VectorXd& reducedState();
  const Eigen::VectorXd& angles();
  const Eigen::VectorXd& velocities();
  const Eigen::VectorXd& wholeCommand();
  const Eigen::VectorXd& wholeState();

  Eigen::MatrixXd C_U_, C_X_, C_q_;
  int n_d_ = 0;
  Eigen::VectorXd x_, q_, dq_, u_w_;
};

}  // namespace skygraph
