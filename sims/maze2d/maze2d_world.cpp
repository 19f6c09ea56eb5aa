#include "sims/maze2d/maze2d_world.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace skygraph::maze2d {
namespace {

// Far below any layout's feature size, far above the rounding of a point-segment distance.
constexpr double kOnWallTolerance = 1e-9;

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

bool inBox(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

double distanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

std::string point(const Eigen::Vector2d& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}

Layout layoutWithWalls(std::initializer_list<std::array<double, 4>> segments) {
  Layout layout;
  for (const auto& s : segments) {
    layout.walls.push_back({Eigen::Vector2d(s[0], s[1]), Eigen::Vector2d(s[2], s[3])});
  }
  return layout;
}

}  // namespace

bool Plane::contains(const Eigen::Vector2d& x) const {
  return x1_min <= x.x() && x.x() <= x1_max && x2_min <= x.y() && x.y() <= x2_max;
}

std::vector<std::string> Layout::validate() const {
  std::vector<std::string> problems;
  if (!(plane.x1_min < plane.x1_max) || !(plane.x2_min < plane.x2_max)) {
    problems.push_back("plane bounds are empty: min must be below max on both axes");
  }
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const Wall& w = walls[i];
    if (!w.p1.allFinite() || !w.p2.allFinite()) {
      problems.push_back("wall " + std::to_string(i) + " has a non-finite coordinate");
    } else if ((w.p1 - w.p2).norm() <= kOnWallTolerance) {
      problems.push_back("wall " + std::to_string(i) + " has zero length at " + point(w.p1));
    }
  }
  if (!start.allFinite()) {
    problems.push_back("start has a non-finite coordinate");
  } else {
    if (!plane.contains(start)) {
      problems.push_back("start " + point(start) + " is outside the plane");
    }
    for (std::size_t i = 0; i < walls.size(); ++i) {
      if (distanceToSegment(start, walls[i].p1, walls[i].p2) <= kOnWallTolerance) {
        problems.push_back("start " + point(start) + " lies on wall " + std::to_string(i));
      }
    }
  }
  if (!goal.allFinite()) {
    problems.push_back("goal has a non-finite coordinate");
  }
  if (!(goal_radius > 0.0)) {
    std::ostringstream s;
    s << "goal radius must be positive, got " << goal_radius;
    problems.push_back(s.str());
  }
  if (!(0.0 <= wind.rho_w1 && wind.rho_w1 <= wind.rho_w2)) {
    problems.push_back("wind radii must satisfy 0 <= rho_w1 <= rho_w2");
  }
  return problems;
}

std::map<int, Layout> shippedLayouts() {
  // Walls [x1, y1, x2, y2] from SkyAI's benchmark defaults (benchmarks/maze2d, TRealWorld::Init),
  // as recorded in maze2d.json; start, goal and wind are that benchmark's defaults too.
  std::map<int, Layout> layouts;
  layouts[0] = layoutWithWalls({{-0.7, 1.0, -0.7, 0.25},
                                {-0.8, 0.0, -0.4, 0.0},
                                {-0.4, 0.0, -0.4, 0.5},
                                {-0.5, -0.5, -0.1, -0.15},
                                {-0.1, -0.15, -0.1, 0.5},
                                {-0.1, 0.5, 0.1, 0.5},
                                {0.1, 0.5, 0.1, -1.0},
                                {0.4, 0.5, 0.4, -0.3},
                                {0.4, -0.3, 0.6, 0.2},
                                {0.6, 0.2, 0.6, 1.0}});
  layouts[1] = layoutWithWalls({{-0.7, 1.0, -0.7, 0.25},
                                {-0.8, 0.0, -0.4, 0.0},
                                {-0.4, 0.0, -0.4, 0.5},
                                {-0.5, -0.5, -0.1, -0.15},
                                {-0.1, -0.15, -0.1, 0.5},
                                {-0.1, 0.5, 0.1, 0.5},
                                {0.1, 0.5, 0.1, 0.0},
                                {0.1, -0.5, 0.4, -0.3},
                                {0.4, -0.3, 0.6, 0.2},
                                {0.6, 0.2, 0.6, 1.0}});
  layouts[2] =
      layoutWithWalls({{-0.5, 1.0, -0.5, 0.0}, {-0.1, 0.0, 0.1, -1.0}, {0.5, 1.0, 0.5, 0.0}});
  // SkyAI calls this one the easy maze.
  layouts[3] = layoutWithWalls({{-0.1, 1.0, 0.1, -0.2}});
  layouts[4] = layoutWithWalls({{-0.2, -1.0, 0.2, 0.2},
                                {0.2, -1.0, 0.2, 0.2},
                                {-0.7, 1.0, -0.2, 0.6},
                                {0.3, 1.0, -0.2, 0.6}});
  // Layout 0 closed by the border of the plane, so the robot cannot leave it.
  const Layout border = layoutWithWalls({{-1.0, -1.0, 1.0, -1.0},
                                         {1.0, -1.0, 1.0, 1.0},
                                         {1.0, 1.0, -1.0, 1.0},
                                         {-1.0, 1.0, -1.0, -1.0}});
  layouts[10] = layouts[0];
  layouts[10].walls.insert(layouts[10].walls.end(), border.walls.begin(), border.walls.end());
  return layouts;
}

Layout shippedLayout(int map_kind) {
  auto layouts = shippedLayouts();
  const auto it = layouts.find(map_kind);
  if (it == layouts.end()) {
    throw std::out_of_range("no shipped Maze2D layout for MapKind " + std::to_string(map_kind));
  }
  return std::move(it->second);
}

Eigen::Vector2d wind(const Wind& w, const Eigen::Vector2d& x) {
  // eq. B.1: radially outward, stepwise in ||x||.
  const double r = x.norm();
  if (r < w.rho_w1 || r == 0.0) return Eigen::Vector2d::Zero();
  return x / r * (r < w.rho_w2 ? w.w1 : w.w2);
}

bool segmentsCross(const Eigen::Vector2d& a1, const Eigen::Vector2d& a2, const Eigen::Vector2d& b1,
                   const Eigen::Vector2d& b2) {
  const double d1 = cross(b1, b2, a1);
  const double d2 = cross(b1, b2, a2);
  const double d3 = cross(a1, a2, b1);
  const double d4 = cross(a1, a2, b2);
  if (d1 * d2 > 0.0 || d3 * d4 > 0.0) return false;
  // On one line the orientation test alone would call disjoint pieces crossing.
  if (d1 == 0.0 && d2 == 0.0) {
    return inBox(b1, b2, a1) || inBox(b1, b2, a2) || inBox(a1, a2, b1) || inBox(a1, a2, b2);
  }
  return true;
}

World::World(Layout layout, WorldOptions options)
    : layout_(std::move(layout)), options_(options), x_(layout_.start) {
  const auto problems = layout_.validate();
  if (!problems.empty()) {
    std::string message = "invalid Maze2D layout:";
    for (const auto& p : problems) message += "\n  " + p;
    throw std::invalid_argument(message);
  }
  wall_directions_.reserve(layout_.walls.size());
  for (const Wall& w : layout_.walls) {
    // Algorithm 7, line 5.
    wall_directions_.push_back((w.p1 - w.p2).normalized());
  }
}

void World::reset() {
  x_ = layout_.start;
  steps_ = 0;
  goal_given_ = false;
  penalty_given_ = false;
}

double World::time() const {
  return static_cast<double>(steps_) * options_.time_step;
}

StepResult World::step(const Eigen::Vector2d& u_in) {
  // Algorithm 7, line 1.
  Eigen::Vector2d u = u_in;
  const double u_norm = u.norm();
  if (u_norm > options_.u_max) u *= options_.u_max / u_norm;

  // Line 2.
  Eigen::Vector2d dx = u;
  if (!options_.windless) dx += wind(layout_.wind, x_);

  // Lines 3-7: slide along the first crossed wall; a second crossing after sliding means a corner.
  const std::size_t n = layout_.walls.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d to = x_ + dx;
    if (!segmentsCross(layout_.walls[i].p1, layout_.walls[i].p2, x_, to)) continue;
    const Eigen::Vector2d& u_wall = wall_directions_[i];
    dx = u_wall.dot(dx) * u_wall;
    const Eigen::Vector2d slid = x_ + dx;
    for (std::size_t j = 0; j < n; ++j) {
      if (j != i && segmentsCross(layout_.walls[j].p1, layout_.walls[j].p2, x_, slid)) {
        dx.setZero();
        break;
      }
    }
    break;
  }

  // Line 8.
  x_ += dx;
  ++steps_;

  // r = r_g - r_sc - r_os, eq. 2.12.
  StepResult result;
  // eq. 2.14 charges u~ of eq. 2.11, the displacement actually commanded: u after the clamp of
  // line 1, as SkyAI does.
  result.reward = -options_.step_cost_factor * u.squaredNorm() * options_.time_step;
  // eq. 2.13 and 2.15 are evaluated at x' and paid once per episode.
  result.reached_goal = (layout_.goal - x_).norm() < layout_.goal_radius;
  if (result.reached_goal && !goal_given_) {
    result.reward += options_.goal_reward;
    goal_given_ = true;
  }
  result.out_of_plane = !layout_.plane.contains(x_);
  if (result.out_of_plane && !penalty_given_) {
    result.reward -= options_.out_of_plane_penalty;
    penalty_given_ = true;
  }
  // Counting steps avoids the drift of summing dt; the tolerance absorbs rounding of steps * dt.
  result.timed_out = time() - options_.max_time > 1e-9 * options_.time_step;
  return result;
}

}  // namespace skygraph::maze2d
