// Samples a running Maze2D graph for the maze view: the layout, the BFs and DCOB targets, the
// robot's path in the current episode, V(x) = max_a Q(x, a) on a grid, greedy arrows, and where
// a dynamics model says each action leads.
// Runs on the engine thread (it only reads modules; it changes nothing).
#pragma once

#include <optional>
#include <vector>

#include "app/maze/maze_snapshot.h"
#include "engine/core/graph.h"
#include "engine/run/episode_loop.h"

namespace skygraph {
class Maze2D;
class NGnetNode;
namespace fa {
class ActionValueFunction;
}
namespace model {
class FeatureDynamics;
}
}  // namespace skygraph

namespace skygraph::app {

class MazeSampler {
 public:
  // Records the robot; every `period_s` of wall time also returns a whole snapshot. Nothing when
  // the graph has no Maze2D.
  // With `settled`, the episode is over: the whole snapshot of its end, now.
  std::optional<MazeSnapshot> sample(Graph& g, EpisodeLoop& loop, bool settled = false,
                                     double period_s = 0.05);

 private:
  void locate(Graph& g, EpisodeLoop& loop);
  void fillValues(MazeSnapshot& s);
  void fillModel(MazeSnapshot& s);

  bool located_ = false;
  std::vector<const Module*> seen_;  // the modules at locate(): the canvas may change them
  Maze2D* maze_ = nullptr;
  Module* bf_ = nullptr;
  Module* action_ = nullptr;
  fa::ActionValueFunction* const* q_ = nullptr;
  model::FeatureDynamics* const* model_ = nullptr;
  const int* episode_now_ = nullptr;
  const double* return_now_ = nullptr;
  const Eigen::VectorXd* x_ = nullptr;
  MazeSnapshot base_;  // the parts that do not change during a run
  long episode_ = -1;
  std::vector<std::array<double, 2>> trajectory_;
  double last_emit_ = 0;
  // V(x) and the arrows change slowly and cost a grid of evaluations: refreshed less often.
  double last_values_ = 0;
  double values_cost_ = 0;  // wall seconds the last V(x) grid took
  MazeSnapshot values_;
};

}  // namespace skygraph::app
