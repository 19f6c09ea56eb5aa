#pragma once

#include <memory>
#include <optional>

#include "nodes/action/action_executor.h"
#include "nodes/action/dcob.h"
#include "nodes/bf/ngnet_node.h"
#include "nodes/fa/wire_set.h"

namespace skygraph {

// What DCOB and WF-DCOB share: BFTrans (section 4.2) built on the BFs they read, with C_p, C_d
// and the low-level controller Ctrl as parameters.
class BFTransExecutor : public ActionExecutor {
 public:
  Param<Eigen::MatrixXd> cp{this, "cp", Eigen::MatrixXd(0, 0),
                            "C_p as a matrix (q = C_p x); empty: the identity (eq. 4.12)."};
  Param<Eigen::MatrixXd> cd{this, "cd", Eigen::MatrixXd(0, 0),
                            "C_d as a matrix (dq = C_d x); empty: zero (eq. 4.13)."};
  Param<double> f_abbrev{this, "f_abbrev", 1.0, "F_abbrev of eq. 4.8.", {.min = 1e-9}};
  Param<std::string> controller{this, "controller", "displacement",
                                "Ctrl: \"displacement\" outputs q^d(t+dt) - C_p(x) (eq. 4.14, "
                                "Maze2D); \"target\" outputs q^d(t+dt) for a robot whose joints "
                                "hold their own PD loop (the humanoid).",
                                {.choices = {"displacement", "target"}}};

  InPort<bf::NGnet> bfs{this, "bfs", "The basis functions whose centers the actions aim at."};
  InPort<Eigen::VectorXd> state{this, "state", "The state x."};
  InPort<Eigen::VectorXd> features{this, "features", "phi(x), for D_n of eq. 4.7."};

  void reset() override;

 protected:
  void startAt(double g, const Eigen::VectorXd& q_trg);
  bool finishedAt(double t_a) const override { return bftrans_->finished(t_a); }
  void commandAt(double t_a, double dt, Eigen::VectorXd& u) override;
  int commandSize() const override { return bftrans_ ? static_cast<int>(bftrans_->qDimension()) : 0; }

  std::unique_ptr<action::BFTrans> bftrans_;
  Eigen::VectorXd q_d_;
};

class DCOBNode final : public BFTransExecutor {
 public:
  static NodeInfo info() {
    return {"DCOB", "action",
            "The discrete action set DCOB (section 4.3): action a = (g, k) moves along a cubic "
            "trajectory towards the center of BF k with interval factor g, cut short where the "
            "state reaches the nearest BF (BFTrans, eqs. 4.1-4.8). |A| = |I| x |K|; index a = k "
            "|I| + m. Link `action_end` to the learner, the learner's action to `execute`."};
  }
  Param<std::vector<double>> interval_factors{this, "interval_factors", {0.3},
                                              "The set I of interval factors g (eq. 4.15).",
                                              {.min = 1e-9}};
  Slot<ActionIndex> execute{this, "execute", handler<&DCOBNode::onExecute>,
                            "Starts DCOB action a at the current state."};

  std::vector<ConfigProblem> configure() override;
  void reset() override;

 private:
  void onExecute(const ActionIndex& a);
  std::optional<action::DCOB> dcob_;
};

class WFDCOBNode final : public BFTransExecutor {
 public:
  static NodeInfo info() {
    return {"WFDCOB", "action",
            "WF-DCOB (section 4.4): the continuous BFTrans action space explored by wire-fitting "
            "around each DCOB action. `wires` gives one control wire per DCOB action, U_i = "
            "(g_i, q_trg_i) initialized by eq. 4.10 and kept in its region by eq. 4.11 after "
            "every update; `execute` runs the U the learner chose."};
  }
  Param<Eigen::MatrixXd> interval_ranges{this, "interval_ranges", matrixOf({{0.1, 0.5}}),
                                         "I_R: rows [g_s, g_e] (eq. 4.9; Maze2D: [[0.1, 0.5]])."};
  Slot<Eigen::VectorXd> execute{this, "execute", handler<&WFDCOBNode::onExecute>,
                                "Starts the BFTrans action U = (g, q_trg)."};
  OutPort<fa::WireSet> wires{this, "wires", &wire_set_, "The control wires for wire-fitting."};

  std::vector<ConfigProblem> configure() override;
  void reset() override;

 private:
  void onExecute(const Eigen::VectorXd& U);
  std::optional<action::WFDCOB> wfdcob_;
  fa::WireSet wire_set_;
};

}  // namespace skygraph
