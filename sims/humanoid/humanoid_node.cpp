#include "sims/humanoid/humanoid_node.h"

#include <stdexcept>

namespace skygraph {

void HumanoidNode::reset() {
  humanoid::HumanoidOptions o;
  o.quick_step_iterations = solver_iterations();
  model_ = std::make_unique<humanoid::HumanoidModel>(o);
  publish();
}

void HumanoidNode::publish() {
  state_ = model_->state();
  body_contact_ = model_->bodyContact();
  head_contact_ = model_->headContact();
}

void HumanoidNode::onEpisodeStart(const EpisodeInfo&) {
  model_->reset();
  ended_ = false;
  publish();
}

void HumanoidNode::onControlStep(const StepInfo& step) {
  if (ended_) return;
  if (command.linked()) {
    const Eigen::VectorXd& u = command.get();
    if (u.size() != humanoid::kJointCount)
      fail("command has " + std::to_string(u.size()) + " elements, not " +
           std::to_string(humanoid::kJointCount));
    if (command_mode() == "torque")
      model_->setTorques(u);
    else
      model_->setTargets(u);
  }
  model_->step(step.dt);
  publish();
  if (model_->unstable()) {
    // The state of an unstable step is not for learning from: the episode ends here.
    ended_ = true;
    warn("the simulation became unstable at t = " + formatNumber(model_->time()) +
         " s (a joint far past its stop or exploding velocities); the episode ends");
    end.emit({"unstable"});
  }
}

}  // namespace skygraph
