#pragma once

#include <memory>

#include "engine/core/module.h"
#include "engine/core/registry.h"
#include "sims/humanoid/humanoid_model.h"
#include "sims/render/scene_source.h"

namespace skygraph {

// The robot's links as render shapes, with a camera that follows the body.
void appendHumanoidScene(const humanoid::HumanoidModel& model, render::Scene& scene);

// The ODE humanoid of section 2.4.2 as a node: each control step it takes the 17 joint targets
// (or torques) from `command`, advances the simulation by dt, and publishes the whole-body state.
class HumanoidNode final : public Module, public render::SceneSource {
 public:
  static NodeInfo info() {
    return {"Humanoid", "sim",
            "The 17-joint small humanoid of thesis section 2.4.2 in ODE (1.20 kg, 0.2 ms steps, "
            "an embedded PD loop per joint clipped at 1.029 Nm). Each control step it applies "
            "`command` (17 target joint angles, or torques with command_mode \"torque\") and "
            "advances by dt. `state` is the 47-value whole-body state: position, quaternion, "
            "linear and angular velocity, 17 joint angles, 17 joint velocities. A simulation that "
            "becomes unstable ends the episode with reason \"unstable\" and a warning; the task "
            "decides the penalty."};
  }

  Param<std::string> command_mode{this, "command_mode", "target",
                                  "\"target\": joint angles for the embedded PD loop; \"torque\": "
                                  "joint torques, clipped at the limit.",
                                  {.choices = {"target", "torque"}}};
  Param<std::string> start_pose{this, "start_pose", "standing",
                                "\"standing\" (crawling, turning), or lying face down as the 4-DoF "
                                "crawling task begins (section 4.5.2): \"lying\" in SkyAI's pose "
                                "(body tilted 83.5 degrees, arms over the head, knees bent), "
                                "\"lying_flat\" straight, the standing pose turned 90 degrees.",
                                {.choices = {"standing", "lying", "lying_flat"}}};
  Param<double> torque_limit{this, "torque_limit", 10.5 * 9.8 / 100.0,
                             "Torque limit of every joint in Nm (thesis: 1.03), for the PD loop "
                             "and for direct torques alike.",
                             {.min = 0}};
  Param<std::string> stepper{this, "stepper", "exact",
                             "ODE's solver: \"exact\" (dWorldStep, the LCP solved exactly, as SkyAI "
                             "stepped) or \"quick\" (dWorldQuickStep, solver_iterations "
                             "iterations per step: faster, less exact).",
                             {.choices = {"exact", "quick"}}};
  Param<int> solver_iterations{this, "solver_iterations", 20,
                               "Iterations of ODE's quick stepper per 0.2 ms step.", {.min = 1}};
  Param<std::string> fall_contact{this, "fall_contact", "raw",
                                  "Which ground contacts of the body and head count (for the "
                                  "falls of r_fd): \"raw\" any contact during a step; "
                                  "\"filtered\" SkyAI's: each contact signal through a "
                                  "second-order low-pass filter (10 Hz, Q 0.8), counted above "
                                  "0.1, so a touch of a few milliseconds is no fall.",
                                  {.choices = {"raw", "filtered"}}};

  Slot<EpisodeInfo> episode_start{this, "episode_start", handler<&HumanoidNode::onEpisodeStart>,
                                  "Puts the robot back in its standing pose."};
  Slot<StepInfo> control_step{this, "control_step", handler<&HumanoidNode::onControlStep>,
                              "Applies `command` and simulates dt."};
  InPort<Eigen::VectorXd> command{this, "command", "17 joint targets (rad) or torques (Nm).",
                                  {.required = false}};
  OutPort<Eigen::VectorXd> state{this, "state", &state_, "The 47-value whole-body state."};
  OutPort<bool> body_contact{this, "body_contact", &body_contact_,
                             "The body touched the ground during the last step."};
  OutPort<bool> head_contact{this, "head_contact", &head_contact_,
                             "The head touched the ground during the last step."};
  Signal<EpisodeEnd> end{this, "end", "\"unstable\" when the simulation blows up."};

  void reset() override;

  const humanoid::HumanoidModel& model() const { return *model_; }
  void appendScene(render::Scene& scene) const override;

 private:
  void onEpisodeStart(const EpisodeInfo&);
  void onControlStep(const StepInfo& step);
  void publish();
  void placeAtStart();

  std::unique_ptr<humanoid::HumanoidModel> model_;
  Eigen::VectorXd state_ = Eigen::VectorXd::Zero(humanoid::kStateDim);
  bool body_contact_ = false;
  bool head_contact_ = false;
  bool ended_ = false;
};

}  // namespace skygraph
