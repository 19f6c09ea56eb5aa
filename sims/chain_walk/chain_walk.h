#pragma once

#include "engine/core/module.h"
#include "engine/core/registry.h"

namespace skygraph {

// A chain of states with an exit at each end: the smallest environment for teaching what a
// graph, an episode and a learning curve are.
class ChainWalk final : public Module {
 public:
  static NodeInfo info() {
    return {"ChainWalk", "sim",
            "A chain of `length` states; the walker starts in the middle and moves left (action 0) "
            "or right (action 1), slipping the other way with probability `slip`. Reaching the "
            "right end pays `goal_reward`, the left end `fail_reward`, each move `step_reward`; "
            "either end finishes the episode."};
  }

  Param<int> length{this, "length", 7, "Number of states, ends included.", {.min = 3}};
  Param<double> slip{this, "slip", 0.1, "Probability that a move goes the other way.",
                     {.min = 0, .max = 1}};
  Param<double> goal_reward{this, "goal_reward", 1.0, "Reward on reaching the right end."};
  Param<double> fail_reward{this, "fail_reward", -1.0, "Reward on reaching the left end."};
  Param<double> step_reward{this, "step_reward", -0.01, "Reward of every move."};

  Slot<EpisodeInfo> episode_start{this, "episode_start", handler<&ChainWalk::onEpisodeStart>,
                                  "Puts the walker in the middle."};
  Slot<ActionIndex> act{this, "act", handler<&ChainWalk::onAct>, "Moves left (0) or right (1)."};
  OutPort<int> state{this, "state", &state_, "The walker's position, 0 .. length-1."};
  Signal<double> reward{this, "reward", "The reward of each move."};
  Signal<EpisodeEnd> end{this, "end", "Sent when the walker reaches an end."};

  void reset() override { state_ = length() / 2; }
  void saveState(Json& s) const override { s["state"] = state_; }
  void loadState(const Json& s) override { state_ = s.at("state").get<int>(); }

 private:
  void onEpisodeStart(const EpisodeInfo&) { state_ = length() / 2; }
  void onAct(const ActionIndex& a);
  int state_ = 0;
};

}  // namespace skygraph
