#pragma once

#include <optional>

#include "nodes/action/action_executor.h"
#include "nodes/action/radial_actions.h"
#include "nodes/fa/wire_set.h"

namespace skygraph {

class RadialActionsNode final : public ActionExecutor {
 public:
  static NodeInfo info() {
    return {"RadialActions", "action",
            "The radial action set R_N of Maze2D (eqs. 4.18-4.19): action a moves in direction "
            "(-sin(a 2pi/N), cos(a 2pi/N)) at u_max per step for `duration` seconds."};
  }
  Param<int> directions{this, "directions", 16, "N_dir, the number of directions.", {.min = 1}};
  Param<double> u_max{this, "u_max", 0.03, "Norm of the command per step.", {.min = 0}};
  Param<double> duration{this, "duration", 0.1, "T_R, how long an action lasts.",
                         {.min = 1e-9, .unit = "s"}};
  Slot<ActionIndex> execute{this, "execute", handler<&RadialActionsNode::onExecute>,
                            "Starts action a."};

  void reset() override;

 private:
  void onExecute(const ActionIndex& a);
  bool finishedAt(double t_a) const override { return t_a >= duration() - 1e-9; }
  void commandAt(double, double, Eigen::VectorXd& u) override { u = current_; }
  int commandSize() const override { return 2; }

  std::optional<action::RadialActions> set_;
  Eigen::VectorXd current_ = Eigen::VectorXd::Zero(2);
};

class RadialWiresNode final : public ActionExecutor {
 public:
  static NodeInfo info() {
    return {"RadialWires", "action",
            "The wire-fitting baseline WF_N of Maze2D (eq. 4.20): N control wires start on the "
            "radial directions and stay within their own sector of the unit disk; `execute` "
            "moves at u_max * U for `duration` seconds."};
  }
  Param<int> directions{this, "directions", 16, "N_dir, the number of wires.", {.min = 1}};
  Param<double> u_max{this, "u_max", 0.03, "Norm of the command per step for |U| = 1.", {.min = 0}};
  Param<double> duration{this, "duration", 0.1, "T_WF, how long an action lasts.",
                         {.min = 1e-9, .unit = "s"}};
  Slot<Eigen::VectorXd> execute{this, "execute", handler<&RadialWiresNode::onExecute>,
                                "Starts the continuous action U (a 2-D vector)."};
  OutPort<fa::WireSet> wires{this, "wires", &wire_set_, "The control wires for wire-fitting."};

  void reset() override;

 private:
  void onExecute(const Eigen::VectorXd& U);
  bool finishedAt(double t_a) const override { return t_a >= duration() - 1e-9; }
  void commandAt(double, double, Eigen::VectorXd& u) override { u = current_; }
  int commandSize() const override { return 2; }

  std::optional<action::RadialWireFitting> set_;
  fa::WireSet wire_set_;
  Eigen::VectorXd current_ = Eigen::VectorXd::Zero(2);
};

}  // namespace skygraph
