// What MazeView draws: one moment of a Maze2D task and the agent learning it, as plain data so
// that the view needs nothing from the engine. Coordinates are the task's own, on the plane
// [-half_size, half_size]^2 (half_size 1 in the thesis), y up.
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace skygraph::app {

// A Gaussian basis function, drawn as its 1-sigma ellipse.
struct BfEllipse {
  std::array<double, 2> center{};
  std::array<double, 4> covariance{};  // row-major 2x2, symmetric
};

// Greedy action at a point: the direction (and relative size) of the best action there.
struct GreedyArrow {
  double x = 0.0;
  double y = 0.0;
  double dx = 0.0;
  double dy = 0.0;
};

struct MazeSnapshot {
  // False for "no maze here": a graph without a Maze2D, or nothing sampled yet. The view then
  // shows its placeholder and ignores every other field.
  bool valid = false;

  std::vector<std::array<double, 4>> walls;  // segments x1, y1, x2, y2
  std::array<double, 2> start{};
  std::array<double, 2> goal{};
  double goal_radius = 0.15;
  double half_size = 1.0;

  // The wind (eq. B.1), as the simulator computes it, at the cell centers of a wind_n by wind_n
  // grid over the plane, row-major from the bottom row; and the radii where its strength steps.
  int wind_n = 0;
  std::vector<std::array<double, 2>> wind;
  double rho_w1 = 0.5;
  double rho_w2 = 1.0;

  std::vector<BfEllipse> bfs;
  std::vector<std::array<double, 2>> targets;     // DCOB target points
  std::vector<std::array<double, 2>> trajectory;  // robot positions of the current episode

  // V(x) = max_a Q(x, a) sampled at cell centers of an nx by ny grid over the plane, row-major
  // with row 0 at the bottom (lowest y): values[iy * value_nx + ix]. NaN cells are left blank.
  int value_nx = 0;
  int value_ny = 0;
  std::vector<double> values;
  // The greedy action at the same cell centers, indexed like `values`: its index among the
  // learner's actions (-1 where unknown) and its Q. Either may be empty; the hover readout then
  // leaves the action out.
  std::vector<int> greedy_action;
  std::vector<double> greedy_q;
  // Names of the actions by index, for the readout; "action k" where missing or empty.
  std::vector<std::string> action_labels;

  std::vector<GreedyArrow> arrows;
  // What a dynamics model (chapter 5) learned: for each action a, one arrow per BF from its
  // center mu_i to the centroid sum_j F_a[j,i] mu_j / sum_j F_a[j,i] of the states F_a moves it
  // to (eq. 5.6: for MixFS that includes the state-space part); dx = dy = 0 where the column
  // holds almost nothing. Empty without a model.
  std::vector<std::vector<GreedyArrow>> model_arrows;
  std::optional<std::array<double, 2>> robot;

  int episode = -1;  // no caption part when negative
  double episode_return = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace skygraph::app
