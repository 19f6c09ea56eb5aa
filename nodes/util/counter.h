#pragma once

#include "engine/core/module.h"
#include "engine/core/registry.h"

namespace skygraph {

class Counter final : public Module {
 public:
  static NodeInfo info() {
    return {"Counter", "util", "Counts the events that reach `tick`; `clear` sets it back to 0."};
  }

  Slot<Trigger> tick{this, "tick", handler<&Counter::onTick>, "Adds one (takes any signal)."};
  Slot<Trigger> clear{this, "clear", handler<&Counter::onClear>, "Sets the count to 0 (takes any signal)."};
  OutPort<int> count{this, "count", &count_, "Events counted."};

  void reset() override { count_ = 0; }
  void saveState(Json& s) const override { s["count"] = count_; }
  void loadState(const Json& s) override { count_ = s.at("count").get<int>(); }

 private:
  void onTick() { ++count_; }
  void onClear() { count_ = 0; }
  int count_ = 0;
};

}  // namespace skygraph
