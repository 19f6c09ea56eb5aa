#pragma once

#include "engine/core/module.h"
#include "engine/core/registry.h"

namespace skygraph {

// The reward and episode ends of BioloidML-crawling (section 2.4.3, eq. 2.22).
class BioloidTaskNode final : public Module {
 public:
  static NodeInfo info() {
    return {"BioloidTask", "task",
            "BioloidML-crawling of thesis section 2.4.3: each control cycle (link it after the "
            "Bioloid's) pays r(t) dt with r = v_IR - 0.15 (eq. 2.22), so the return is the "
            "distance crawled towards the wall (in the Bioloid's ir_unit, cm) less 0.15 per "
            "second. The episode ends after "
            "max_time (50 s) or when the robot touches the wall (reason \"wall\"; on the real "
            "robot the operator decides)."};
  }

  Param<double> max_time{
      this, "max_time", 50.0, "The episode ends once t > max_time.", {.min = 0.0, .unit = "s"}};
  Param<double> time_penalty{this,
                             "time_penalty",
                             0.15,
                             "The constant of eq. 2.22, the penalty per second of elapsed time.",
                             {.unit = "ir_unit/s"}};
  Param<bool> end_at_wall{this, "end_at_wall", true,
                          "End the episode when the robot touches "
                          "the wall."};

  Slot<EpisodeInfo> episode_start{this, "episode_start", handler<&BioloidTaskNode::onEpisodeStart>,
                                  "Starts the clock."};
  Slot<StepInfo> control_step{this, "control_step", handler<&BioloidTaskNode::onControlStep>,
                              "Pays this cycle's reward (link after the Bioloid's step)."};
  InPort<double> v_ir{this, "v_ir", "v_IR, the Bioloid's filtered velocity towards the wall."};
  InPort<bool> wall_contact{
      this, "wall_contact", "The robot touched the wall.", {.required = false}};
  Signal<double> reward{this, "reward", "r(t) dt for each control cycle."};
  Signal<EpisodeEnd> end{this, "end", "\"max_time\" or \"wall\"."};

  void reset() override;
  void saveState(Json& s) const override;
  void loadState(const Json& s) override;

 private:
  void onEpisodeStart(const EpisodeInfo&) { reset(); }
  void onControlStep(const StepInfo& step);

  double time_ = 0.0;
  bool ended_ = false;
};

}  // namespace skygraph
