// Section 5.5.1's accuracy test of a dynamics model: the 1-D robot x' = max(min(1.2 x + 0.5,
// 2), -1) (eq. 5.10) with one action, sampled uniformly, the model trained on line, and its RMS
// error over a fixed test set reported as each episode's return.
#pragma once

#include "engine/core/module.h"
#include "engine/core/registry.h"
#include "nodes/model/model_nodes.h"

namespace skygraph {

class Line1DModelTest final : public Module {
 public:
  static NodeInfo info() {
    return {"Line1DModelTest", "model",
            "Section 5.5.1 (figure 5.1): at each control step x ~ U[x_min, x_max], x' = "
            "max(min(1.2 x + 0.5, 2), -1) (eq. 5.10) is sent on `transition` for a model to learn "
            "from; after `samples` of them the episode ends and its return is the model's RMS "
            "error sqrt(mean_n |f_a(phi(x_n), x_n) - phi(f(x_n))|^2) over x_n = x_min, x_min + "
            "test_step, ..., x_max. Episode e's return is the error after N_smp = samples (e + 1)."};
  }
  Param<double> x_min{this, "x_min", -2.5, "Lower end of the sampled and tested states."};
  Param<double> x_max{this, "x_max", 2.5, "Upper end."};
  Param<double> test_step{this, "test_step", 0.02, "Spacing of the test states.", {.min = 1e-6}};
  Param<int> samples{this, "samples", 10, "Samples per episode.", {.min = 1}};
  InPort<model::FeatureDynamics*> model{this, "model", "The model under test."};
  InPort<bf::NGnet> bfs{this, "bfs", "The BFs phi of the model."};
  Slot<StepInfo> control_step{this, "control_step", handler<&Line1DModelTest::onControlStep>,
                              "Draws one sample."};
  Signal<model::Transition> transition{this, "transition", "The sample, for the model."};
  Signal<double> rms{this, "rms", "The RMS error, once per episode (link to the loop's reward)."};
  Signal<EpisodeEnd> end{this, "end", "Ends the episode after `samples` samples."};
  OutPort<Eigen::VectorXd> state{this, "state", &x_, "The last sampled x (for the BFs' `state`)."};
  OutPort<int> action_count{this, "action_count", &one_, "1: eq. 5.10 has a single action."};

  std::vector<ConfigProblem> configure() override;
  void reset() override { drawn_ = 0; }
  void saveState(Json& s) const override { s["drawn"] = drawn_; }
  void loadState(const Json& s) override { drawn_ = s.at("drawn").get<long>(); }

  static double dynamics(double x) { return std::max(std::min(1.2 * x + 0.5, 2.0), -1.0); }
  // The RMS error of `m` over the test states.
  double testError(model::FeatureDynamics& m, const bf::NGnet& net) const;

 private:
  void onControlStep(const StepInfo&);
  long drawn_ = 0;
  int one_ = 1;
  Eigen::VectorXd x_ = Eigen::VectorXd::Zero(1), x_next_ = Eigen::VectorXd::Zero(1);
};

}  // namespace skygraph
