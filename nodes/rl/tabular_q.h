#pragma once

#include <vector>

#include "engine/core/module.h"
#include "engine/core/registry.h"

namespace skygraph {

// One-step Q-learning over a table (Watkins 1989): the smallest learner that shows a graph
// learning. The function-approximation learners of the thesis (Peng's Q(lambda)) are in nodes/rl.
class TabularQ final : public Module {
 public:
  static NodeInfo info() {
    return {"TabularQ", "rl",
            "Q-learning on a table of discrete states and actions with epsilon-greedy selection. "
            "At each `step` it updates the previous action's value from the reward since then and "
            "the state read from `state`, then emits its next `action`. An episode that ends in a "
            "terminal state (any reason but a time or step limit) has next value 0; a limit "
            "bootstraps."};
  }

  Param<int> states{this, "states", 0, "Number of discrete states.", {.min = 1, .required = true}};
  Param<int> actions{this, "actions", 2, "Number of discrete actions.", {.min = 1}};
  Param<double> alpha{this, "alpha", 0.1, "Step size.", {.min = 0, .max = 1}};
  Param<double> gamma{this, "gamma", 0.9, "Discount factor per action.", {.min = 0, .max = 1}};
  Param<double> epsilon{this, "epsilon", 0.1, "Probability of a random action.", {.min = 0, .max = 1}};
  Param<double> epsilon_decay{this, "epsilon_decay", 0.0,
                              "epsilon_N = epsilon * exp(-epsilon_decay * N) after N episodes.",
                              {.min = 0}};
  Param<double> initial_q{this, "initial_q", 0.0, "Initial value of every Q(s, a)."};

  InPort<int> state{this, "state", "The current discrete state."};
  Slot<StepInfo> step{this, "step", handler<&TabularQ::onStep>, "Learn from the last action, act again."};
  Slot<double> reward{this, "reward", handler<&TabularQ::onReward>, "A reward for the current action."};
  Slot<EpisodeResult> episode_end{this, "episode_end", handler<&TabularQ::onEpisodeEnd>,
                                  "Final update of the episode."};
  Signal<ActionIndex> action{this, "action", "The chosen action."};
  OutPort<Eigen::MatrixXd> q{this, "q", &q_, "The Q table, states x actions."};

  std::vector<ConfigProblem> configure() override;
  void reset() override;
  void saveState(Json& s) const override;
  void loadState(const Json& s) override;

 private:
  void onStep(const StepInfo& info);
  void onReward(const double& r) { reward_sum_ += r; }
  void onEpisodeEnd(const EpisodeResult& result);
  int readState();
  int greedy(int s);
  void update(double target);

  Eigen::MatrixXd q_;
  int prev_state_ = -1;
  int prev_action_ = -1;
  double reward_sum_ = 0;
  long episodes_ = 0;
};

}  // namespace skygraph
