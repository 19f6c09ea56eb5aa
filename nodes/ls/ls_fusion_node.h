// LS fusion as a node (thesis chapter 6, algorithm 5): it generates WF-DCOB behavior modules
// while the robot learns, adds them to the running graph, and chooses the one that runs each
// episode by UCB-Boltzmann selection.
//
// How a graph gives it its spaces: for each space pair (U, X) named in `spaces`, say "s3", the
// graph holds the space's DoF node `s3_dof` (linked to the robot's state, shared by the space's
// behaviors) and a template behavior `s3_bf` (NGnet with the default BFs), `s3_act` (WFDCOB),
// `s3_q` (WireFitting) and `s3_learner` (QLambda), linked among themselves and to `s3_dof` as
// one WF-DCOB graph is, and to nothing else: the template never runs. A generated behavior
// `<this id>_B<n>_...` copies the template's parameters and links; the node then links the
// selected behavior to the run through itself (its `behavior_*` signals relay the loop's) and to
// the robot, the task and the loop, so one behavior acts at a time.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/core/module.h"
#include "engine/core/registry.h"
#include "nodes/ls/ls_fusion.h"
#include "nodes/ls/transfer.h"

namespace skygraph {

class LSFusionNode final : public Module {
 public:
  static NodeInfo info() {
    return {"LSFusion", "ls",
            "Learning-strategy fusion (chapter 6, algorithm 5): every n_lsbh episodes it lets "
            "LS-scratch, LS-accelerating and LS-freeing propose WF-DCOB behavior modules for each "
            "space in `spaces`, picks the behavior of the next episodes by UCB-Boltzmann "
            "selection (eqs. 6.3-6.4) over the existing and the proposed ones, and adds a "
            "selected new one to the running graph as `<id>_B<n>_{bf,act,q,learner}`, copied "
            "from the space's template `<space>_{bf,act,q,learner}`. Link loop.episode_prepare, "
            "episode_start, control_step (before the robot's) and episode_end to it."};
  }

  Param<std::string> spaces{this, "spaces", "",
                            "The space pairs (U, X), comma-separated: prefixes of a DoF node "
                            "`<space>_dof` and a template behavior `<space>_{bf,act,q,learner}`.",
                            {.required = true}};
  Param<std::string> no_default_bfs{
      this, "no_default_bfs", "",
      "Spaces without default BFs (the thesis's X_16), comma-separated: no LS-scratch there; "
      "their template `bf` stands for the wiring only."};
  Param<std::string> strategies{this, "strategies", "scratch,accelerating,freeing",
                                "The behavior LSs used, comma-separated: scratch, accelerating, "
                                "freeing."};
  Param<std::string> task_name{this, "task_name", "crawling", "Task^(B) of the behaviors."};
  Param<std::string> robot{this, "robot", "robot", "The robot node: its `command`."};
  Param<std::string> task{this, "task", "task",
                          "The task node: its `reward`, `action_end` and `command`."};
  Param<std::string> loop{this, "loop", "loop", "The EpisodeLoop: its `action`."};
  Param<double> f_ucb{this, "f_ucb", 2.0, "f_UCB of eq. 6.3.", {.min = 0}};
  Param<double> alpha_R{this, "alpha_R", 0.05, "alpha_R of eqs. 6.1-6.2.", {.min = 1e-9, .max = 1}};
  Param<int> n_lsbh{this, "n_lsbh", 10, "N_LSBh: episodes between selections.", {.min = 2}};
  Param<int> n_lssp{this, "n_lssp", 20, "N_LSSp: episodes between supplementary LSs.", {.min = 1}};
  Param<double> tau_lsd0{this, "tau_lsd0", 20.0, "tau_lsd0 of UCB-Boltzmann selection.",
                         {.min = 0}};
  Param<double> tau_lsd_decay{this, "tau_lsd_decay", 0.004, "delta_tau_lsd per episode.",
                              {.min = 0}};
  Param<double> sigma_th{this, "sigma_th", 0.2,
                         "sigma_th: a source is trained enough when sigma_B / sigma_max_B is "
                         "below it.",
                         {.min = 1e-9, .max = 1}};
  Param<double> f_accel{this, "f_accel", 0.95, "f_accel of LS-accelerating, in (0, 1).",
                        {.min = 1e-9, .max = 1}};
  Param<int> max_behaviors{this, "max_behaviors", 20, "The most behaviors per task (at most 20).",
                           {.min = 1, .max = 20}};
  Param<double> transfer_tau0{this, "transfer_tau0", 0.1,
                              "tau0 of the learner of a transferred behavior (section 6.6.2).",
                              {.min = 0}};
  Param<double> transfer_tau_decay{this, "transfer_tau_decay", 0.02,
                                   "delta_tau of a transferred behavior's learner.", {.min = 0}};

  Slot<EpisodeInfo> episode_prepare{this, "episode_prepare",
                                    handler<&LSFusionNode::onEpisodePrepare>,
                                    "Selects the behavior of this episode (every n_lsbh)."};
  Slot<EpisodeInfo> episode_start{this, "episode_start", handler<&LSFusionNode::onEpisodeStart>,
                                  "Relays the start to the selected behavior."};
  Slot<StepInfo> control_step{this, "control_step", handler<&LSFusionNode::onControlStep>,
                              "Relays the step to the selected behavior's action node."};
  Slot<EpisodeResult> episode_end{this, "episode_end", handler<&LSFusionNode::onEpisodeEnd>,
                                  "Updates the selected behavior's statistics (R = return / T), "
                                  "then relays the end."};
  Signal<EpisodeInfo> behavior_start{this, "behavior_start", "episode_start, for the behavior."};
  Signal<StepInfo> behavior_step{this, "behavior_step", "control_step, for the behavior."};
  Signal<EpisodeResult> behavior_end{this, "behavior_end", "episode_end, for the behavior."};
  OutPort<int> selected{this, "selected", &selected_,
                        "The number n of the selected behavior B<n> (-1 before the first)."};
  OutPort<int> behavior_count{this, "behavior_count", &count_, "|B| of the task."};
  OutPort<double> performance{this, "performance", &last_R_, "R of the last episode."};

  std::vector<ConfigProblem> configure() override;
  void reset() override;
  void saveState(Json& s) const override;
  void loadState(const Json& s) override;

  const ls::LsFusion& fusion() const { return *fusion_; }

 private:
  void onEpisodePrepare(const EpisodeInfo& e);
  void onEpisodeStart(const EpisodeInfo& e);
  void onControlStep(const StepInfo& s) { behavior_step.emit(s); }
  void onEpisodeEnd(const EpisodeResult& r);

  std::vector<std::string> spaceIds() const;
  std::string behaviorPrefix(const ls::Behavior& b) const;
  std::string templatePrefix(const std::string& space) const { return space + "_"; }
  // The structure changes that build behavior `b` (a proposal just selected) from its template.
  void postBuild(const ls::Behavior& b);
  // Links (or unlinks) a behavior's modules to the run.
  void postActivation(const ls::Behavior& b, bool connect);
  // Gives a just-built transfer its source's wire-fitting parameters (eqs. 6.8-6.10, 6.17-6.19).
  void transferWires(const ls::Behavior& b);
  const Eigen::MatrixXd* matrixPort(const std::string& node, const std::string& port) const;
  Module& moduleOf(const std::string& id) const;

  std::unique_ptr<ls::LsFusion> fusion_;
  std::string active_;    // the behavior whose modules are linked to the run
  std::string to_init_;   // a transfer built at this episode's prepare, to take its wires
  int selected_ = -1;
  int count_ = 0;
  double last_R_ = 0.0;
};

}  // namespace skygraph
