#pragma once

#include <vector>

#include "engine/core/module.h"
#include "engine/core/registry.h"

namespace skygraph {

// Dynamics-based allocation (section 2.3.3): records (x, u, dx/dt) while the robot moves at
// random, then fits the NGnet dynamics model of eq. 2.9 by EM with unit division and deletion
// and saves its BFs for NGnet's allocation "file".
class DynamicsAllocationNode final : public Module {
 public:
  static NodeInfo info() {
    return {"DynamicsAllocation", "bf",
            "Dynamics-based BF allocation (thesis section 2.3.3, eq. 2.9): each control step it "
            "records the `state` x, the `command` u and dx/dt; after `episodes` episodes it fits "
            "the NGnet model dx/dt = sum_k (A_k (x, u) + b_k) phi_k(x) by EM with unit division "
            "and deletion (after Sato and Ishii 2000) and writes the `units` BFs to `save_bfs` in "
            "the run directory. Feed it random motions (RandomActions)."};
  }

  Param<int> units{this, "units", 202, "K, the number of BFs (5-DoF-Dyn: 202).", {.min = 1}};
  Param<int> episodes{this, "episodes", 10, "Episodes of data before the model is fitted.",
                      {.min = 1}};
  Param<int> every{this, "every", 1, "Record every n-th control step.", {.min = 1}};
  Param<int> max_iterations{this, "max_iterations", 200, "EM iterations in all.", {.min = 1}};
  Param<std::string> save_bfs{this, "save_bfs", "dynamics_bfs.json",
                              "The BF file written in the run directory.", {.run_output = true}};

  Slot<EpisodeInfo> episode_start{this, "episode_start",
                                  handler<&DynamicsAllocationNode::onEpisodeStart>,
                                  "A new episode: dx/dt is not taken across episodes."};
  Slot<StepInfo> control_step{this, "control_step", handler<&DynamicsAllocationNode::onControlStep>,
                              "Records a sample (link after the sim's step)."};
  Slot<Trigger> episode_end{this, "episode_end", handler<&DynamicsAllocationNode::onEpisodeEnd>,
                            "Counts episodes; fits and saves after the last."};
  InPort<Eigen::VectorXd> state{this, "state", "The state x the BFs will live in."};
  InPort<Eigen::VectorXd> command{this, "command", "The command u (e.g. target joint angles)."};
  OutPort<int> samples{this, "samples", &samples_, "Samples recorded so far."};

  void reset() override;

 private:
  void onEpisodeStart(const EpisodeInfo&);
  void onControlStep(const StepInfo& step);
  void onEpisodeEnd();
  void fit();

  std::vector<Eigen::VectorXd> xs_, us_, ys_;
  Eigen::VectorXd last_x_, last_u_;
  bool have_last_ = false;
  long step_ = 0;
  int episodes_done_ = 0;
  int samples_ = 0;
};

}  // namespace skygraph
