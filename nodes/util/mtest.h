#pragma once

#include "engine/core/module.h"
#include "engine/core/registry.h"

namespace skygraph {

// MTest of the thesis's communication benchmark: the module form of TTest in figure 3.2.
class MTest final : public Module {
 public:
  static NodeInfo info() {
    return {"MTest", "test",
            "The work unit of the thesis's communication benchmark (figure 3.2): each `step` "
            "repeats a += (a % 10 == 0) ? 2 : 1 n2 times; `a` starts at 1."};
  }

  Param<int> n2{this, "n2", 1, "Repetitions of the update per step (N2).", {.min = 0}};
  Slot<Trigger> step{this, "step", handler<&MTest::onStep>, "One Step() of figure 3.2."};
  OutPort<int> a{this, "a", &a_, "The accumulated value."};

  void reset() override { a_ = 1; }
  void saveState(Json& s) const override { s["a"] = a_; }
  void loadState(const Json& s) override { a_ = s.at("a").get<int>(); }

  // Public so that the benchmark can call it without ports ("No com" of table 3.1).
  void onStep() {
    int v = a_;
    const int n = n2();
    for (int i = 0; i < n; ++i) v += (v % 10 == 0) ? 2 : 1;
    a_ = v;
  }

 private:
  int a_ = 1;
};

}  // namespace skygraph
