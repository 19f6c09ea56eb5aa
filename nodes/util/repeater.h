#pragma once

#include "engine/core/module.h"
#include "engine/core/registry.h"

namespace skygraph {

// MRepeater of the thesis's communication benchmark (section 3.4, figure 3.3).
class Repeater final : public Module {
 public:
  static NodeInfo info() {
    return {"Repeater", "util",
            "On each `run`, emits `step` `times` times in a row (MRepeater of the thesis's "
            "communication benchmark, section 3.4)."};
  }

  Param<int> times{this, "times", 1, "How many `step` signals each `run` emits.", {.min = 0}};
  Slot<Trigger> run{this, "run", handler<&Repeater::onRun>, "Starts a burst (takes any signal)."};
  Signal<Trigger> step{this, "step", "Emitted `times` times per run."};

 private:
  void onRun() {
    const int n = times();
    for (int i = 0; i < n; ++i) step.emit();
  }
};

}  // namespace skygraph
