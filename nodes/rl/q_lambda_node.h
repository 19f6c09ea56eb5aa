#pragma once

#include <memory>

#include "engine/core/module.h"
#include "engine/core/registry.h"
#include "nodes/fa/fa_nodes.h"
#include "nodes/model/transition.h"
#include "nodes/rl/peng_q_lambda.h"

namespace skygraph {

// Peng's Q(lambda) (eq. 2.1) with Boltzmann / WF-Boltzmann selection (eqs. 2.5, 2.8), acting
// once per action of an action node and learning from the rewards of its control steps.
class QLambdaNode final : public Module {
 public:
  static NodeInfo info() {
    return {"QLambda", "rl",
            "Peng's Q(lambda) learning (eq. 2.1) over any approximator `avf`. At episode start "
            "and at each `action_end` it updates from the action just finished, with R_n the sum "
            "of its control steps' rewards and gamma applied once per action (eq. 4.40), then "
            "picks the next action by Boltzmann selection at temperature tau (eqs. 2.5, 2.8): "
            "`action` carries the index, `continuous_action` the wire's U for wire-fitting. "
            "alpha = alpha0 exp(-alpha_decay N_eps) (floor alpha_min), tau = tau0 exp(-tau_decay "
            "N_eps). Defaults are the thesis's Maze2D settings (section 4.5.1)."};
  }

  Param<double> gamma{this, "gamma", 0.9, "Discount factor per action.", {.min = 0, .max = 1}};
  Param<double> lambda{this, "lambda", 0.9, "Trace decay.", {.min = 0, .max = 1}};
  Param<double> alpha0{this, "alpha0", 0.3, "Initial step size.", {.min = 0, .max = 1}};
  Param<double> alpha_decay{this, "alpha_decay", 0.002, "delta_alpha per episode.", {.min = 0}};
  Param<double> alpha_min{this, "alpha_min", 0.0, "Floor of the step size.", {.min = 0, .max = 1}};
  Param<double> tau0{this, "tau0", 0.1, "Initial temperature; 0 is greedy.", {.min = 0}};
  Param<double> tau_decay{this, "tau_decay", 0.005, "delta_tau per episode.", {.min = 0}};
  Param<double> tau_min{this, "tau_min", 0.0, "Floor of the temperature.", {.min = 0}};
  Param<std::string> trace{this, "trace", "replacing",
                           "\"replacing\": clip each trace element at 1 after Tr = gamma lambda "
                           "(Tr + grad Q), as SkyAI did (linear approximators only, section "
                           "2.1.1); \"replacing_max\": Singh and Sutton's max(Tr, grad Q); "
                           "\"accumulating\": eq. 2.1d as written.",
                           {.choices = {"replacing", "replacing_max", "accumulating"}}};
  Param<std::string> terminal_value{this, "terminal_value", "zero",
                                    "Value of the next state when an episode ends in a terminal "
                                    "state: \"zero\" (eq. 2.1's reading) or \"bootstrap\" (SkyAI "
                                    "kept bootstrapping). Time limits always bootstrap.",
                                    {.choices = {"zero", "bootstrap"}}};
  Param<std::string> value_timing{this, "value_timing", "now",
                                  "Q(x_n, u_n) and V(x_n) of eq. 2.1 with the weights of "
                                  "\"now\" (the update) or \"at_selection\" (cached when u_n was "
                                  "chosen, as SkyAI did).",
                                  {.choices = {"now", "at_selection"}}};

  InPort<Eigen::VectorXd> features{this, "features", "phi(x) of the current state."};
  InPort<fa::ActionValueFunction*> avf{this, "avf", "The approximator to learn."};
  Slot<EpisodeInfo> episode_start{this, "episode_start", handler<&QLambdaNode::onEpisodeStart>,
                                  "Clears the trace and picks the first action (link after the "
                                  "environment's episode_start)."};
  Slot<double> reward{this, "reward", handler<&QLambdaNode::onReward>,
                      "A control step's reward, added to the running action's R_n."};
  Slot<Trigger> action_end{this, "action_end", handler<&QLambdaNode::onActionEnd>,
                           "The action finished: learn from it and pick the next."};
  Slot<EpisodeResult> episode_end{this, "episode_end", handler<&QLambdaNode::onEpisodeEnd>,
                                  "Learns from the last action of the episode."};
  Signal<ActionIndex> action{this, "action", "The chosen action (or control wire) index."};
  Signal<Eigen::VectorXd> continuous_action{this, "continuous_action",
                                            "The chosen wire's U_i (wire-fitting only)."};
  Signal<model::Transition> transition{this, "transition",
                                       "After each update: phi(x_n), u_n, R_n, phi(x_{n+1}) and "
                                       "the TD error, for a planner (DynaMG), fitted Q "
                                       "iteration (FittedQIteration) or a model."};
  OutPort<double> alpha{this, "alpha", &alpha_, "The step size of this episode."};
  OutPort<double> tau{this, "tau", &tau_, "The temperature of this episode."};
  OutPort<double> td_error{this, "td_error", &td_error_, "e' of eq. 2.1b at the last update."};

  void reset() override;
  void saveState(Json& s) const override;
  void loadState(const Json& s) override;

 private:
  // An action as the learner keeps it until it is learned from.
  struct Taken {
    Eigen::VectorXd phi;  // phi(x_n)
    int choice = -1;
    Eigen::VectorXd u;    // U of the chosen wire (wire-fitting)
    double reward = 0;    // R_n so far
    bool active = false;
  };

  void onEpisodeStart(const EpisodeInfo&);
  void onReward(const double& r) { current_.reward += r; }
  void onActionEnd();
  void onEpisodeEnd(const EpisodeResult& result);
  void learn(Taken& a, const Eigen::VectorXd& phi_next, bool terminal);
  void choose();
  fa::ActionRef ref(const Taken& a) const;

  fa::ActionValueFunction* q_ = nullptr;
  std::unique_ptr<rl::PengQLambda> learner_;
  long episodes_ = 0;
  double alpha_ = 0;
  double tau_ = 0;
  double td_error_ = 0;
  Taken current_;
  Taken previous_;  // under value_timing "at_selection", the action learned after the next is chosen
  Eigen::VectorXd values_;
};

}  // namespace skygraph
