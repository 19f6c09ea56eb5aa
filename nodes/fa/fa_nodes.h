#pragma once

#include <memory>

#include "engine/core/module.h"
#include "engine/core/registry.h"
#include "nodes/fa/linear_q.h"
#include "nodes/fa/wire_fitting.h"
#include "nodes/fa/wire_set.h"

SKYGRAPH_TYPE(skygraph::fa::ActionValueFunction*, "action_value_function",
              "An action value function Q(x, u) a learner updates (LFA-NGnet, wire-fitting).");

namespace skygraph {

// Both approximators hand the learner a pointer to themselves and checkpoint their parameters.
class ApproximatorNode : public Module {
 public:
  InPort<int> feature_count{this, "feature_count", "Length of the feature vector phi(x)."};
  OutPort<fa::ActionValueFunction*> avf{this, "avf", &avf_,
                                        "The approximator, for a learner to read and update."};

  void saveState(Json& s) const override { s["parameters"] = toJson(avf_->parameters()); }
  void loadState(const Json& s) override;

 protected:
  fa::ActionValueFunction* avf_ = nullptr;
};

class LinearQNode final : public ApproximatorNode {
 public:
  static NodeInfo info() {
    return {"LinearQ", "fa",
            "LFA-NGnet (section 2.2.1): Q(x, a) = theta_a^T phi(x) for each of `action_count` "
            "discrete actions, theta starting at zero."};
  }
  InPort<int> action_count{this, "action_count", "Number of discrete actions (an action set's size)."};

  void reset() override;

 private:
  std::unique_ptr<fa::LinearQ> q_;
};

class WireFittingNode final : public ApproximatorNode {
 public:
  static NodeInfo info() {
    return {"WireFitting", "fa",
            "Wire-fitting (section 2.2.2, eqs. 2.6-2.7): control wires q_i(x) = theta_i^T phi(x) "
            "with constant actions U_i, initialized and constrained by the action node that "
            "supplies `wires` (WF-DCOB, radial wires)."};
  }
  Param<double> smoothing{this, "smoothing", fa::WireFitting::kDefaultSmoothing,
                          "C of eq. 2.7.", {.min = 0}};
  Param<double> gradient_clip{this, "gradient_clip", 1.0,
                              "Each element of grad Q is clipped to [-c, c] before the update "
                              "(SkyAI's 1; the thesis is silent); 0: no clip. Near a wire the "
                              "gradient of its U_i grows without bound.",
                              {.min = 0}};
  InPort<fa::WireSet> wires{this, "wires", "The control wires of the action space."};

  void reset() override;

 private:
  std::unique_ptr<fa::WireFitting> wf_;
};

}  // namespace skygraph
