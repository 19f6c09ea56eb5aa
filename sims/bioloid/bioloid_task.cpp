#include "sims/bioloid/bioloid_task.h"

#include <cmath>

namespace skygraph {

void BioloidTaskNode::reset() {
  time_ = 0.0;
  ended_ = false;
}

void BioloidTaskNode::onControlStep(const StepInfo& step) {
  if (ended_) return;
  const double r = (v_ir.get() - time_penalty()) * step.dt;  // eq. 2.22 over one cycle
  if (!std::isfinite(r)) {
    // The Bioloid ends an unstable episode itself; a NaN must never reach the learner.
    ended_ = true;
    end.emit({"unstable"});
    return;
  }
  time_ += step.dt;
  reward.emit(r);
  if (end_at_wall() && wall_contact.linked() && wall_contact.get()) {
    ended_ = true;
    end.emit({"wall"});
  } else if (time_ > max_time() - 1e-9) {
    ended_ = true;
    end.emit({"max_time"});
  }
}

void BioloidTaskNode::saveState(Json& s) const {
  s = {{"time", time_}, {"ended", ended_}};
}

void BioloidTaskNode::loadState(const Json& s) {
  time_ = s.at("time");
  ended_ = s.at("ended");
}

}  // namespace skygraph
