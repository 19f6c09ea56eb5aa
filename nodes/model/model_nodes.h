// Chapter 5's models as nodes. Each learns from the transitions that reach its `transition` slot:
// a planner's `model_update` (DynaMG sends each one before it plans), section 5.5.1's accuracy
// test, or, in chapter 6, LS-model; a planner reads it through `model`.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/core/module.h"
#include "engine/core/registry.h"
#include "nodes/bf/ngnet_node.h"
#include "nodes/model/feature_dynamics.h"
#include "nodes/model/model_files.h"
#include "nodes/model/reward_model.h"
#include "nodes/model/transition.h"

SKYGRAPH_TYPE(skygraph::model::FeatureDynamics*, "dynamics_model",
              "A dynamics model of the feature space, phi' ~ F_a phi(x) (chapter 5).");
SKYGRAPH_TYPE(skygraph::model::RewardModel*, "reward_model",
              "A reward model R ~ b_a^T phi(x) (eq. 5.2).");

namespace skygraph {

// What both dynamics nodes share: the step size, the constraint, the learning slot, the saved
// parameters.
class DynamicsModelNode : public Module {
 public:
  Param<double> alpha{this, "alpha", 0.1, "Step size of the model's updates (sections 5.5.1-2).",
                      {.min = 0, .max = 1}};
  Param<bool> constrain{this, "constrain", true,
                        "Keep F_a for planning in [0, 1] with column sums at most 1 (section "
                        "5.3.3)."};
  Param<std::string> save_model{this, "save_model", "",
                                "If set, the learned model is written to this file in the run "
                                "directory every `save_every` episodes.",
                                {.run_output = true}};
  Param<int> save_every{this, "save_every", 100, "Episodes between writes of save_model.",
                        {.min = 1}};
  InPort<int> action_count{this, "action_count", "Number of discrete actions."};
  Slot<model::Transition> transition{this, "transition", handler<&DynamicsModelNode::onTransition>,
                                     "Learns from one transition (link DynaMG's model_update "
                                     "here)."};
  Slot<EpisodeResult> episode_end{this, "episode_end", handler<&DynamicsModelNode::onEpisodeEnd>,
                                  "Counts episodes for save_model (optional)."};
  OutPort<model::FeatureDynamics*> model{this, "model", &model_ptr_,
                                         "The model, for a planner to read and update."};
  OutPort<int> extractions{this, "extractions", &DynamicsModelNode::countExtractions,
                           "How many times F_a was computed for planning."};

  // The model learns from `t` (x, phi, x' and phi' filled in from `bfs` when the sender left
  // them out); a non-finite F_a or prediction stops the run naming this node.
  void learn(const model::Transition& t);

  void saveState(Json& s) const override {
    s["model"] = model_ptr_->save();
    s["episodes"] = episodes_;
  }
  void loadState(const Json& s) override;

 protected:
  virtual const bf::NGnet* network() const = 0;
  void writeModel();
  std::unique_ptr<model::FeatureDynamics> model_;
  model::FeatureDynamics* model_ptr_ = nullptr;
  long episodes_ = 0;

 private:
  void onTransition(const model::Transition& t) { learn(t); }
  void onEpisodeEnd(const EpisodeResult& r);
  const int& countExtractions();
  virtual std::string fileText() const { return model_ptr_->save().dump(1) + "\n"; }
  int extractions_ = 0;
  Eigen::VectorXd phi_, phi_next_;
};

class SimpleDynamicsNode final : public DynamicsModelNode {
 public:
  static NodeInfo info() {
    return {"SimpleDynamics", "model",
            "The Simple dynamics model of chapter 5: phi' ~ F_a phi(x) (eq. 5.1), learned by "
            "F_a += alpha (phi' - F_a phi) phi^T (algorithm 3, line 13) from F_a = 0. "
            "Dyna-MG (Simple) plans with it."};
  }
  InPort<int> feature_count{this, "feature_count", "Number of features |K|."};
  InPort<bf::NGnet> bfs{this, "bfs",
                        "Optional: phi for transitions that arrive without features.",
                        {.required = false}};
  void reset() override;

 private:
  const bf::NGnet* network() const override { return bfs.linked() ? &bfs.get() : nullptr; }
};

class MixFSDynamicsNode final : public DynamicsModelNode {
 public:
  static NodeInfo info() {
    return {"MixFSDynamics", "model",
            "The MixFS dynamics model (section 5.3): phi' ~ dF_a phi(x) + phi(x + A_a x + B_a "
            "phi(x) + d_a) (eqs. 5.7-5.8), learned by algorithm 4: first the state-space part "
            "towards x', then dF_a towards phi(x'). Planning reads F_a[j,i] = f_a(e_i, mu_i)[j] "
            "(eq. 5.6), computed only when planning asks after a change (section 5.3.3). "
            "`reuse_file` starts A_a and d_a from a model learned elsewhere (section 5.4.1)."};
  }
  Param<std::string> reuse_file{this, "reuse_file", "",
                                "A model file saved by another run (save_model): its A_a and d_a "
                                "are reused, its dF_a and B_a (tied to its BFs) are not "
                                "(section 5.4.1). Relative to the graph file's folder."};
  InPort<bf::NGnet> bfs{this, "bfs", "The BFs phi and their centers mu_i."};
  void reset() override;
  std::vector<ConfigProblem> configure() override;

 private:
  const bf::NGnet* network() const override { return &bfs.get(); }
  std::string fileText() const override;
  model::ReusedDynamics reused_;
  bool reusing_ = false;
};

class RewardModelNode final : public Module {
 public:
  static NodeInfo info() {
    return {"RewardModel", "model",
            "The reward model R ~ b_a^T phi(x) (eq. 5.2), learned by b_a += alpha (R - b_a^T "
            "phi) phi (algorithm 3, line 14). b_a starts at zero (NO_RWD_SRC) or, with "
            "`reward_sources`, at Phi^# R for the sources (x_i, R_i) of the file (eq. 5.9, "
            "section 5.4.2): GOAL_RWD_SRC and GOAL_OUT_RWD_SRC of section 5.5.2."};
  }
  Param<double> alpha{this, "alpha", 0.1, "Step size of the model's updates.",
                      {.min = 0, .max = 1}};
  Param<std::string> reward_sources{this, "reward_sources", "",
                                    "A reward-source file; empty: no reward source. Relative to "
                                    "the graph file's folder."};
  Param<Eigen::VectorXd> state_min{this, "state_min", Eigen::Vector2d(-1.5, -1.5),
                                   "Lower corner of the state space the sources must lie in."};
  Param<Eigen::VectorXd> state_max{this, "state_max", Eigen::Vector2d(1.5, 1.5),
                                   "Upper corner of that state space."};
  InPort<int> action_count{this, "action_count", "Number of discrete actions."};
  InPort<bf::NGnet> bfs{this, "bfs", "The BFs phi (for the sources' phi(x_i))."};
  Slot<model::Transition> transition{this, "transition", handler<&RewardModelNode::onTransition>,
                                     "Learns from one transition (link DynaMG's model_update "
                                     "here)."};
  OutPort<model::RewardModel*> model{this, "model", &model_ptr_,
                                     "The model, for a planner to read and update."};

  std::vector<ConfigProblem> configure() override;
  void reset() override;
  void learn(const model::Transition& t);
  void saveState(Json& s) const override { s["model"] = model_->save(); }
  void loadState(const Json& s) override;

 private:
  void onTransition(const model::Transition& t) { learn(t); }
  std::vector<model::RewardSource> sources_;
  std::unique_ptr<model::RewardModel> model_;
  model::RewardModel* model_ptr_ = nullptr;
  Eigen::VectorXd phi_;
};

}  // namespace skygraph
