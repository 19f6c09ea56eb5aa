#pragma once

#include <memory>

#include "engine/core/module.h"
#include "engine/core/registry.h"
#include "nodes/fa/fa_nodes.h"
#include "nodes/model/transition.h"
#include "nodes/rl/fitted_q.h"

namespace skygraph {

// Fitted Q iteration combined with Q(lambda) (section 2.1.2): QLambda learns at every action and
// sends the four-tuple here; every N_FQI episodes one FQI iteration refits the same Q.
class FittedQIterationNode final : public Module {
 public:
  static NodeInfo info() {
    return {"FittedQIteration", "rl",
            "Fitted Q iteration (Ernst et al. 2005) combined with Q(lambda), section 2.1.2: link "
            "a QLambda learner's `transition` here and its `avf` to the same approximator. Each "
            "transition is stored as a four-tuple F_n = (x_n, u_n, x_{n+1}, R_n) of the running "
            "episode. At the end of every N_FQI episodes (link `episode_end` after the "
            "learner's) one iteration runs over the four-tuples of the top N_smp episodes ranked "
            "by return: o_n = R_n + gamma max_u Q_{N-1}(x_{n+1}, u) with Q frozen (eqs. 2.2-2.3; "
            "R_n at a terminal x_{n+1}), then `passes` sweeps of theta += alpha (o_n - Q(x_n, "
            "u_n)) grad Q(x_n, u_n), gradient descent on the least squares. The memory keeps at "
            "most memory_episodes episodes (the lowest return dropped first) and max_samples "
            "four-tuples. Defaults: section 7.2 (N_FQI 3, N_smp 10, alpha 0.05); set gamma to "
            "the learner's (0.95 in section 7.2)."};
  }

  Param<int> n_fqi{this, "n_fqi", 3, "N_FQI: episodes between FQI iterations.", {.min = 1}};
  Param<int> n_smp{
      this, "n_smp", 10, "N_smp: the top episodes an iteration learns from.", {.min = 1}};
  Param<double> alpha{
      this, "alpha", 0.05, "The constant step size of the gradient descent.", {.min = 0, .max = 1}};
  Param<double> gamma{this, "gamma", 0.9, "Discount factor (the learner's).", {.min = 0, .max = 1}};
  Param<int> passes{this, "passes", 1, "Gradient descent sweeps per iteration.", {.min = 1}};
  Param<int> memory_episodes{
      this, "memory_episodes", 10, "Episodes kept, the best by return; >= n_smp.", {.min = 1}};
  Param<int> max_samples{
      this, "max_samples", 20000, "Four-tuples the sample memory keeps in all.", {.min = 1}};

  InPort<fa::ActionValueFunction*> avf{this, "avf", "The learner's Q, refitted in place."};
  Slot<model::Transition> transition{this, "transition",
                                     handler<&FittedQIterationNode::onTransition>,
                                     "A transition the learner just learned from (QLambda's "
                                     "`transition`)."};
  Slot<EpisodeResult> episode_end{this, "episode_end", handler<&FittedQIterationNode::onEpisodeEnd>,
                                  "Ranks the episode by its return; every N_FQI episodes runs "
                                  "an iteration (link after the learner's episode_end)."};
  OutPort<int> samples{this, "samples", &samples_, "Four-tuples in the memory."};
  OutPort<int> iterations{this, "iterations", &iterations_, "FQI iterations so far."};
  OutPort<double> fit_error{this, "fit_error", &fit_error_,
                            "Mean of (o_n - Q_{N-1}(x_n, u_n))^2 over the last training set."};

  std::vector<ConfigProblem> configure() override;
  void reset() override;
  void saveState(Json& s) const override;
  void loadState(const Json& s) override;

  const rl::SampleMemory& memory() const { return *memory_; }

 private:
  void onTransition(const model::Transition& t);
  void onEpisodeEnd(const EpisodeResult& result);

  fa::ActionValueFunction* q_ = nullptr;
  std::unique_ptr<rl::FittedQ> fqi_;
  std::unique_ptr<rl::SampleMemory> memory_;
  long episodes_ = 0;
  int samples_ = 0;
  int iterations_ = 0;
  double fit_error_ = 0;
  bool full_warned_ = false;  // once per episode
};

}  // namespace skygraph
