#pragma once

#include "engine/core/module.h"
#include "engine/core/registry.h"

namespace skygraph {

// The rewards and episode ends of HumanoidML: crawling (eqs. 2.16-2.18), turning (eqs.
// 2.19-2.21) and the crawling variant of the 4-DoF configuration (eqs. 4.31-4.34).
class HumanoidTaskNode final : public Module {
 public:
  static NodeInfo info() {
    return {"HumanoidTask", "task",
            "The HumanoidML tasks of thesis sections 2.4.2 and 4.5.2. Each control step (link it "
            "after the Humanoid's) pays r(t) dt: \"crawling\" r = 50 dc_0x - 2e-5 |u|; "
            "\"turning\" r = 2.5 omega_z - 2e-5 |u| - 0.5 |(dc_0x, dc_0y)|; \"crawling_4dof\" "
            "r = 50 (dc_0x e_z1 + dc_0y e_z2) - 5 |omega_z| - 2e-5 |u|. Falling down costs 4 once "
            "per action when the body or head touches the ground (turning: 4 for the body, 0.1 for "
            "the head); link the action node's `action_end` to `action_end`. The episode ends "
            "after max_time (20 s) or once the return drops below min_return (-40)."};
  }

  Param<std::string> task{this, "task", "crawling", "Which reward: eq. 2.16, 2.19 or 4.31.",
                          {.choices = {"crawling", "turning", "crawling_4dof"}}};
  Param<double> max_time{this, "max_time", 20.0, "The episode ends once t > max_time.",
                         {.min = 0.0, .unit = "s"}};
  Param<double> min_return{this, "min_return", -40.0,
                           "The episode ends once the return is below this."};
  Param<double> body_penalty{this, "body_penalty", 4.0,
                             "r_fd when the body link touches the ground.", {.min = 0}};
  Param<double> head_penalty{this, "head_penalty", -1.0,
                             "r_fd when the head touches the ground; negative: the task's own "
                             "(4, or 0.1 for \"turning\")."};
  Param<double> unstable_penalty{this, "unstable_penalty", 40.0,
                                 "Paid once when the simulation becomes unstable.", {.min = 0}};
  Param<double> step_cost{this, "step_cost", 2e-5, "Gain on |u| in r_sc (eqs. 2.18, 2.21, 4.34).",
                          {.min = 0}};

  Slot<EpisodeInfo> episode_start{this, "episode_start", handler<&HumanoidTaskNode::onEpisodeStart>,
                                  "Starts the return and the clock."};
  Slot<StepInfo> control_step{this, "control_step", handler<&HumanoidTaskNode::onControlStep>,
                              "Pays this step's reward (link after the Humanoid's step)."};
  Slot<Trigger> action_end{this, "action_end", handler<&HumanoidTaskNode::onActionEnd>,
                           "A new action begins: the fall penalty may be paid again."};
  Slot<EpisodeEnd> sim_end{this, "sim_end", handler<&HumanoidTaskNode::onSimEnd>,
                           "The Humanoid ended the episode (an unstable simulation): pays "
                           "unstable_penalty. Link the Humanoid's `end` here before the loop."};
  InPort<Eigen::VectorXd> state{this, "state", "The Humanoid's 47-value whole-body state."};
  InPort<Eigen::VectorXd> command{this, "command", "u, for the step cost.", {.required = false}};
  InPort<bool> body_contact{this, "body_contact", "The body touched the ground."};
  InPort<bool> head_contact{this, "head_contact", "The head touched the ground."};
  Signal<double> reward{this, "reward", "r(t) dt for each control step, less fall penalties."};
  Signal<EpisodeEnd> end{this, "end", "\"max_time\" or \"low_return\"."};

  std::vector<ConfigProblem> configure() override;
  void reset() override;
  void saveState(Json& s) const override;
  void loadState(const Json& s) override;

 private:
  void onEpisodeStart(const EpisodeInfo&);
  void onControlStep(const StepInfo& step);
  void onActionEnd() { paid_this_action_ = 0.0; }
  void onSimEnd(const EpisodeEnd& e);
  double rate(const Eigen::VectorXd& x, double dt) const;

  enum class Kind { crawling, turning, crawling_4dof } kind_ = Kind::crawling;
  double head_penalty_ = 4.0;
  double time_ = 0.0;
  double return_ = 0.0;
  double paid_this_action_ = 0.0;
  Eigen::Vector3d last_position_ = Eigen::Vector3d::Zero();
  bool ended_ = false;
};

}  // namespace skygraph
