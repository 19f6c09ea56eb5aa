#pragma once

#include "engine/core/module.h"
#include "engine/core/registry.h"

namespace skygraph {

// Uniformly random actions: the "random motions" the dynamics-based allocation learns its model
// from (section 2.3.3), and a baseline no learner should lose to.
class RandomActions final : public Module {
 public:
  static NodeInfo info() {
    return {"RandomActions", "util",
            "Picks an action uniformly from 0..size-1 whenever `next` fires (link the episode "
            "start and the action node's `action_end`), from the node's own random stream."};
  }

  InPort<int> size{this, "size", "Number of actions to pick from."};
  Slot<Trigger> next{this, "next", handler<&RandomActions::onNext>, "Picks the next action."};
  Signal<ActionIndex> action{this, "action", "The action picked."};

 private:
  void onNext() {
    const int n = size.get();
    if (n < 1) fail("there are no actions to pick from (size " + std::to_string(n) + ")");
    action.emit({rng().uniformInt(n)});
  }
};

}  // namespace skygraph
