#pragma once

#include <memory>

#include "engine/core/module.h"
#include "engine/core/registry.h"
#include "nodes/fa/fa_nodes.h"
#include "nodes/model/model_nodes.h"
#include "nodes/rl/mg_sweeping.h"

namespace skygraph {

// The planning half of Dyna-MG (algorithm 3): a learner (QLambda) sends each transition it
// learned from; this node has the models learn from it, then sweeps.
class DynaMGNode final : public Module {
 public:
  static NodeInfo info() {
    return {"DynaMG", "rl",
            "Dyna-MG (algorithm 3, section 5.2.1) with the learner that feeds it: link a QLambda "
            "learner's `transition` here (lambda 0 is algorithm 3's Q(0)-learning; lambda > 0 is "
            "Dyna-MG with Q(lambda), chapter 6's LS-planning). For each transition it first sends "
            "it on `model_update` for the dynamics and reward models to learn (lines 13-14), then "
            "puts every feature with phi_n[i] > Th_1 on the queue with priority |delta_n "
            "phi_n[i]| (lines 15-17) and pops up to N_pln features i, updating theta_a[j] for "
            "each (j, a) in pred(i) (eqs. 5.3-5.4) by delta = b_a[j] + gamma max_a' theta_a'^T "
            "F_a e_j - theta_a[j] (lines 18-24). N_pln = 0 is Q(0)-learning. Defaults: the Maze2D "
            "settings of section 5.5.2."};
  }

  Param<double> gamma{this, "gamma", 0.9, "Discount factor (the learner's).", {.min = 0, .max = 1}};
  Param<double> alpha{this, "alpha", 0.1, "Step size of the planning updates (line 23).",
                      {.min = 0, .max = 1}};
  Param<int> n_pln{this, "n_pln", 5, "N_pln, queue pops per action; 0: no planning.", {.min = 0}};
  Param<double> th1{this, "th1", 0.2, "Th_1: how active a feature must be to enter the queue.",
                    {.min = 0, .max = 1}};
  Param<double> th2{this, "th2", 0.3, "Th_2: how likely a transition must be to make a "
                    "predecessor (eq. 5.4).", {.min = 0, .max = 1}};

  Param<std::string> terminal_model{this, "terminal_model", "observed",
                                    "What the models learn from a transition that ended the "
                                    "episode: \"observed\", phi(x') as seen (algorithm 3, "
                                    "SkyAI), or \"zero\", phi' = 0 (Sutton et al. 2008's episodic "
                                    "linear Dyna: nothing follows a terminal state, as the "
                                    "learner's terminal_value \"zero\" says).",
                                    {.choices = {"observed", "zero"}}};
  InPort<fa::ActionValueFunction*> avf{this, "avf", "The learner's Q; must be a LinearQ."};
  InPort<model::FeatureDynamics*> dynamics{this, "dynamics", "The dynamics model F_a."};
  InPort<model::RewardModel*> reward_model{this, "reward_model", "The reward model b_a."};
  InPort<Eigen::VectorXd> state{this, "state",
                                "The state x, for models that learn over it (MixFS).",
                                {.required = false}};
  Slot<EpisodeInfo> episode_start{this, "episode_start", handler<&DynaMGNode::onEpisodeStart>,
                                  "Records x_0 (link after the environment's episode_start)."};
  Slot<model::Transition> transition{this, "transition", handler<&DynaMGNode::onTransition>,
                                     "A transition the learner just learned from."};
  Signal<model::Transition> model_update{this, "model_update",
                                         "The transition with its states, for the models to learn "
                                         "from before planning."};
  OutPort<int> queue_size{this, "queue_size", &queue_size_,
                          "Features waiting in the queue when planning began at the last action."};
  OutPort<int> pops{this, "pops", &pops_, "Features popped at the last action."};

  void reset() override;
  void saveState(Json& s) const override;
  void loadState(const Json& s) override;

  const rl::MGPlanner& planner() const { return *planner_; }

 private:
  void onEpisodeStart(const EpisodeInfo&);
  void onTransition(const model::Transition& t);

  std::unique_ptr<rl::MGPlanner> planner_;
  Eigen::VectorXd x_, x_next_;
  Eigen::VectorXd zero_features_;
  int queue_size_ = 0;
  int pops_ = 0;
};

}  // namespace skygraph
