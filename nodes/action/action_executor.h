// What every action node shares: an action runs over control steps, producing a command each
// step, until it is finished; then `action_end` asks the learner for the next one. Link the
// action node's `control_step` before the environment's, so each step's command is ready.
#pragma once

#include "engine/core/module.h"
#include "engine/core/registry.h"

namespace skygraph {

class ActionExecutor : public Module {
 public:
  Slot<StepInfo> control_step{this, "control_step", handler<&ActionExecutor::onControlStep>,
                              "Ends the action if its time is up, then writes this step's command."};
  OutPort<Eigen::VectorXd> command{this, "command", &command_, "The command for this step."};
  OutPort<int> size{this, "size", &size_, "Number of actions (or control wires)."};
  Signal<Trigger> action_end{this, "action_end", "The running action is finished."};

 protected:
  // Called by a subclass's `execute` slot once it has started an action at the current state.
  void begin() {
    active_ = true;
    steps_ = 0;
  }
  virtual bool finishedAt(double t_a) const = 0;
  virtual void commandAt(double t_a, double dt, Eigen::VectorXd& u) = 0;
  virtual int commandSize() const = 0;

  Eigen::VectorXd command_;
  int size_ = 0;

 private:
  void onControlStep(const StepInfo& s) {
    // An action runs at least one step, so one of zero length cannot stall the episode.
    if (active_ && steps_ > 0 && finishedAt(static_cast<double>(steps_) * s.dt)) {
      active_ = false;
      action_end.emit();  // the learner picks the next action, which calls begin()
    }
    if (command_.size() != commandSize()) command_ = Eigen::VectorXd::Zero(commandSize());
    if (!active_) {
      command_.setZero();
      return;
    }
    commandAt(static_cast<double>(steps_) * s.dt, s.dt, command_);
    ++steps_;
  }

  bool active_ = false;
  long steps_ = 0;
};

}  // namespace skygraph
