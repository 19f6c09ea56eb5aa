#pragma once

#include <optional>

#include "nodes/action/action_executor.h"
#include "nodes/action/grid_actions.h"
#include "nodes/fa/wire_set.h"

namespace skygraph {

// What the grid action set and its wire-fitting baseline share: a displacement dq of the joint
// targets held for `duration`, turned into a command every control step (eqs. 4.28-4.29).
class JointDisplacementExecutor : public ActionExecutor {
 public:
  Param<int> n_grid{this, "n_grid", 3, "N_grid, levels per joint (odd: 3 is Grid3, 5 is Grid5).",
                    {.min = 1}};
  Param<double> dphi{this, "dphi", 0.2617993877991494, "Delta phi, the unit of displacement "
                     "(pi/12, eq. 4.27).", {.min = 0, .unit = "rad"}};
  Param<double> duration{this, "duration", 0.1, "T_G (or T_WF), how long an action lasts.",
                         {.min = 1e-9, .unit = "s"}};
  Param<Eigen::MatrixXd> cp{this, "cp", Eigen::MatrixXd(0, 0),
                            "C_p as a matrix (q = C_p x); empty: the identity."};
  Param<Eigen::MatrixXd> cd{this, "cd", Eigen::MatrixXd(0, 0),
                            "C_d as a matrix (dq = C_d x); empty: zero."};
  Param<double> kp{this, "kp", 5.0, "K_p of eq. 4.29.", {.min = 0, .unit = "Nm/rad"}};
  Param<double> kd{this, "kd", 1.6, "K_d of eq. 4.29.", {.min = 0, .unit = "Nms/rad"}};
  Param<std::string> controller{this, "controller", "pd",
                                "\"pd\": the torque of eq. 4.29, K_p (q^d - C_p x) - K_d C_d x; "
                                "\"target\": q^d itself, for joints that hold their own PD loop.",
                                {.choices = {"pd", "target"}}};
  InPort<Eigen::VectorXd> state{this, "state", "The state x."};

  std::vector<ConfigProblem> configure() override;
  void reset() override;

 protected:
  bool finishedAt(double t_a) const override { return t_a >= duration() - 1e-9; }
  void commandAt(double t_a, double dt, Eigen::VectorXd& u) override;
  int commandSize() const override { return static_cast<int>(Cp_.rows()); }
  void startWith(const Eigen::VectorXd& dq);

  std::optional<action::GridActions> grid_;

 private:
  Eigen::MatrixXd Cp_, Cd_;
  Eigen::VectorXd dq_, q_;
};

class GridActionsNode final : public JointDisplacementExecutor {
 public:
  static NodeInfo info() {
    return {"GridActions", "action",
            "The grid action set A_G (eqs. 4.27-4.29, Grid3 and Grid5 of section 4.5.2): each "
            "action adds a displacement from {0, +-dphi, ...} to every joint's target, q^d = "
            "C_p(x) + dq, re-evaluated each step for `duration`. N_grid^N_D actions, the first "
            "joint varying fastest."};
  }
  Slot<ActionIndex> execute{this, "execute", handler<&GridActionsNode::onExecute>,
                            "Starts grid action a."};

 private:
  void onExecute(const ActionIndex& a);
};

class GridWiresNode final : public JointDisplacementExecutor {
 public:
  static NodeInfo info() {
    return {"GridWires", "action",
            "The wire-fitting baseline on the grid (WF3 and WF5 of section 4.5.2, eq. 4.30): one "
            "control wire per grid action, U_i starting at its displacement dq and kept within "
            "`wire_radius` of it (section 2.2.2: \"each U_i is constrained around the "
            "corresponding point on the Grid\"); `execute` holds q^d = C_p(x) + U for "
            "`duration`."};
  }
  Param<bool> constrain_wires{this, "constrain_wires", true,
                              "Keep each U_i inside a ball around its grid point after every "
                              "update (section 2.2.2); false: the wires move freely."};
  Param<double> wire_radius{this, "wire_radius", 0.4,
                            "The ball's radius in units where the grid spans [-1, 1] per joint "
                            "(SkyAI's 0.4; the thesis gives no number): 0.4 dphi for Grid3, "
                            "0.8 dphi for Grid5.",
                            {.min = 0}};
  Slot<Eigen::VectorXd> execute{this, "execute", handler<&GridWiresNode::onExecute>,
                                "Starts the displacement U."};
  OutPort<fa::WireSet> wires{this, "wires", &wire_set_, "The control wires for wire-fitting."};

  void reset() override;

 private:
  void onExecute(const Eigen::VectorXd& U);
  fa::WireSet wire_set_;
};

}  // namespace skygraph
