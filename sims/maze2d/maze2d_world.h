#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

namespace skygraph::maze2d {

// A wall blocks the segment (p1, p2); names follow Appendix B (wall.p1, wall.p2).
struct Wall {
  Eigen::Vector2d p1;
  Eigen::Vector2d p2;
};

// Parameters of eq. B.1.
struct Wind {
  double rho_w1 = 0.5;
  double rho_w2 = 1.0;
  double w1 = 0.01;
  double w2 = 0.08;
};

// X_pl of eq. 2.15, closed on every side.
struct Plane {
  double x1_min = -1.0;
  double x1_max = 1.0;
  double x2_min = -1.0;
  double x2_max = 1.0;

  bool contains(const Eigen::Vector2d& x) const;
};

struct Layout {
  std::vector<Wall> walls;
  Eigen::Vector2d start{-0.8, 0.1};
  Eigen::Vector2d goal{0.75, 0.0};
  double goal_radius = 0.15;
  Wind wind;
  Plane plane;

  // Human-readable problems; empty when the layout is usable.
  std::vector<std::string> validate() const;
};

// The maps of SkyAI's Maze2D benchmark keyed by its MapKind number (0, 1, 2, 3, 4, 10).
std::map<int, Layout> shippedLayouts();

// Throws std::out_of_range for an unknown MapKind.
Layout shippedLayout(int map_kind);

struct WorldOptions {
  double time_step = 0.01;
  double u_max = 0.03;
  // The thesis ends an episode at t > 12 s; SkyAI's benchmark used 100 s.
  double max_time = 12.0;
  double goal_reward = 1.0;
  double step_cost_factor = 25.0;
  double out_of_plane_penalty = 0.5;
  bool windless = false;
};

struct StepResult {
  double reward = 0.0;
  bool reached_goal = false;
  bool out_of_plane = false;
  bool timed_out = false;

  bool done() const { return reached_goal || out_of_plane || timed_out; }
};

// eq. B.1; zero everywhere when the robot is at the origin.
Eigen::Vector2d wind(const Wind& w, const Eigen::Vector2d& x);

// Touching (an end point on the other segment) counts as crossing.
bool segmentsCross(const Eigen::Vector2d& a1, const Eigen::Vector2d& a2, const Eigen::Vector2d& b1,
                   const Eigen::Vector2d& b2);

class World {
 public:
  // Throws std::invalid_argument when layout.validate() reports problems.
  explicit World(Layout layout, WorldOptions options = {});

  void reset();
  StepResult step(const Eigen::Vector2d& u);

  const Eigen::Vector2d& x() const { return x_; }
  double time() const;
  const Layout& layout() const { return layout_; }
  const WorldOptions& options() const { return options_; }

 private:
  Layout layout_;
  WorldOptions options_;
  std::vector<Eigen::Vector2d> wall_directions_;
  Eigen::Vector2d x_;
  long steps_ = 0;
  bool goal_given_ = false;
  bool penalty_given_ = false;
};

}  // namespace skygraph::maze2d
