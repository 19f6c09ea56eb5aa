#pragma once

#include <memory>

#include "engine/core/module.h"
#include "engine/core/registry.h"
#include "sims/maze2d/maze2d_world.h"

namespace skygraph {

// The Maze2D task of section 2.4.1 as a node: the omniwheel robot of appendix B with the
// rewards of eqs. 2.12-2.15.
class Maze2D final : public Module {
 public:
  static NodeInfo info() {
    return {"Maze2D", "sim",
            "The Maze2D navigation task (thesis section 2.4.1, appendix B): a robot on "
            "[-1,1]^2 moves by the displacement `command` each 0.01 s control step (clamped to "
            "0.03), pushed by wind and stopped by walls. Each step pays the goal reward, minus "
            "25|u|^2 dt, minus 0.5 once on leaving the plane; the episode ends at the goal, out "
            "of the plane, or after max_time. `layout` picks one of SkyAI's maps (MapKind 0, 1, "
            "2, 3, 4, 10); `walls`, `start`, `goal` and `goal_radius` override it."};
  }

  Param<int> layout{this, "layout", 0, "SkyAI MapKind of the maze: 0, 1, 2, 3, 4 or 10."};
  Param<Eigen::MatrixXd> walls{this, "walls", Eigen::MatrixXd(0, 4),
                               "Own walls, one row [x1, y1, x2, y2] each; empty: the layout's."};
  Param<Eigen::VectorXd> start{this, "start", Eigen::VectorXd(0),
                               "Own start [x1, x2]; empty: the layout's."};
  Param<Eigen::VectorXd> goal{this, "goal", Eigen::VectorXd(0),
                              "Own goal [x1, x2]; empty: the layout's."};
  Param<double> goal_radius{this, "goal_radius", 0.15, "Radius rho_g of the goal (eq. 2.13).",
                            {.unit = "m"}};
  Param<double> max_time{this, "max_time", 12.0,
                         "The episode ends once t > max_time (the thesis: 12 s; SkyAI's agents: "
                         "100 s).",
                         {.min = 0.01, .unit = "s"}};
  Param<bool> windless{this, "windless", false, "No wind (the variant of chapter 5)."};
  Param<bool> open_plane{this, "open_plane", false,
                         "No walls at all: the plane a reused model learns on (section 5.4.1)."};

  Slot<EpisodeInfo> episode_start{this, "episode_start", handler<&Maze2D::onEpisodeStart>,
                                  "Puts the robot at the start."};
  Slot<StepInfo> control_step{this, "control_step", handler<&Maze2D::onControlStep>,
                              "Moves the robot by `command` (link after the action node's step)."};
  InPort<Eigen::VectorXd> command{this, "command", "Displacement u~ for this step (eq. 2.11)."};
  OutPort<Eigen::VectorXd> state{this, "state", &x_, "The robot's position x = (x1, x2)."};
  Signal<double> reward{this, "reward", "r(t) of eq. 2.12 for each control step."};
  Signal<EpisodeEnd> end{this, "end", "\"goal\", \"out_of_plane\" or \"max_time\"."};

  std::vector<ConfigProblem> configure() override;
  void reset() override;
  void saveState(Json& s) const override;
  void loadState(const Json& s) override;

  const maze2d::World& world() const { return *world_; }

 private:
  void onEpisodeStart(const EpisodeInfo&);
  void onControlStep(const StepInfo& step);
  maze2d::Layout chosenLayout() const;

  std::unique_ptr<maze2d::World> world_;
  Eigen::VectorXd x_ = Eigen::VectorXd::Zero(2);
};

}  // namespace skygraph
