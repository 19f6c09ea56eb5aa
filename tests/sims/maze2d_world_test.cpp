#include "sims/maze2d/maze2d_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace skygraph::maze2d {
namespace {

constexpr double kEps = 1e-12;

Layout openLayout(const Eigen::Vector2d& start) {
  Layout layout;
  layout.start = start;
  return layout;
}

WorldOptions windless() {
  WorldOptions o;
  o.windless = true;
  return o;
}

void addWall(Layout& layout, double x1, double y1, double x2, double y2) {
  layout.walls.push_back({Eigen::Vector2d(x1, y1), Eigen::Vector2d(x2, y2)});
}

bool mentions(const std::vector<std::string>& problems, const std::string& word) {
  for (const auto& p : problems) {
    if (p.find(word) != std::string::npos) return true;
  }
  return false;
}

TEST(Maze2dWorld, ClampsInputToUMax) {
  World world(openLayout({0.0, 0.0}), windless());
  // |(0.3, 0.4)| = 0.5, scaled to 0.03: (0.018, 0.024).
  const StepResult r = world.step({0.3, 0.4});
  EXPECT_NEAR(world.x().x(), 0.018, kEps);
  EXPECT_NEAR(world.x().y(), 0.024, kEps);
  // eq. 2.14 on the clamped input: 25 * 0.03^2 * 0.01.
  EXPECT_NEAR(r.reward, -0.000225, kEps);
  EXPECT_FALSE(r.done());
}

TEST(Maze2dWorld, SmallInputIsNotClamped) {
  World world(openLayout({0.0, 0.0}), windless());
  const StepResult r = world.step({0.01, -0.02});
  EXPECT_NEAR(world.x().x(), 0.01, kEps);
  EXPECT_NEAR(world.x().y(), -0.02, kEps);
  EXPECT_NEAR(r.reward, -25.0 * 0.0005 * 0.01, kEps);
}

TEST(Maze2dWind, HandComputedValues) {
  const Wind w;
  // |(0.45, 0.6)| = 0.75 lies in [rho_w1, rho_w2): (0.45, 0.6) / 0.75 * 0.01.
  const Eigen::Vector2d a = wind(w, {0.45, 0.6});
  EXPECT_NEAR(a.x(), 0.006, kEps);
  EXPECT_NEAR(a.y(), 0.008, kEps);
  // |(0.9, 0.9)| > rho_w2: 0.08 / sqrt(2) per axis.
  const Eigen::Vector2d b = wind(w, {0.9, 0.9});
  EXPECT_NEAR(b.x(), 0.056568542494923796, kEps);
  EXPECT_NEAR(b.y(), 0.056568542494923796, kEps);
  EXPECT_EQ(wind(w, {0.3, 0.2}), Eigen::Vector2d::Zero());
  EXPECT_EQ(wind(w, {0.0, 0.0}), Eigen::Vector2d::Zero());
  // eq. B.1 puts each radius in the outer band.
  EXPECT_NEAR(wind(w, {0.0, -0.5}).y(), -0.01, kEps);
  EXPECT_NEAR(wind(w, {-1.0, 0.0}).x(), -0.08, kEps);
}

TEST(Maze2dWorld, WindPushesOutwardUnlessWindless) {
  World windy(openLayout({0.45, 0.6}));
  windy.step({0.0, 0.0});
  EXPECT_NEAR(windy.x().x(), 0.456, kEps);
  EXPECT_NEAR(windy.x().y(), 0.608, kEps);

  World calm(openLayout({0.45, 0.6}), windless());
  calm.step({0.0, 0.0});
  EXPECT_NEAR(calm.x().x(), 0.45, kEps);
  EXPECT_NEAR(calm.x().y(), 0.6, kEps);
}

TEST(Maze2dSegments, CrossingRules) {
  EXPECT_TRUE(segmentsCross({-1, 0}, {1, 0}, {0, -1}, {0, 1}));
  EXPECT_FALSE(segmentsCross({-1, 0}, {1, 0}, {2, -1}, {2, 1}));
  EXPECT_FALSE(segmentsCross({-1, 0}, {1, 0}, {-1, 0.1}, {1, 0.1}));
  // Touching counts, so a move may not end on a wall.
  EXPECT_TRUE(segmentsCross({-1, 0}, {1, 0}, {0, -1}, {0, 0}));
  EXPECT_TRUE(segmentsCross({-1, 0}, {1, 0}, {0.5, 0.5}, {1.0, 0.0}));
  // On one line: overlap crosses, a gap does not.
  EXPECT_TRUE(segmentsCross({-1, 0}, {1, 0}, {0.5, 0}, {2, 0}));
  EXPECT_FALSE(segmentsCross({-1, 0}, {1, 0}, {2, 0}, {3, 0}));
}

TEST(Maze2dWorld, SlidesAlongHorizontalWall) {
  Layout layout = openLayout({0.0, -0.01});
  addWall(layout, -0.5, 0.0, 0.5, 0.0);
  World world(layout, windless());
  // (0, -0.01) -> (0.02, 0.01) crosses y = 0; Algorithm 7 line 6 keeps only the x motion.
  world.step({0.02, 0.02});
  EXPECT_NEAR(world.x().x(), 0.02, kEps);
  EXPECT_NEAR(world.x().y(), -0.01, kEps);
  // A move that stops short of the wall is untouched.
  world.step({0.01, 0.005});
  EXPECT_NEAR(world.x().x(), 0.03, kEps);
  EXPECT_NEAR(world.x().y(), -0.005, kEps);
}

TEST(Maze2dWorld, SlideDoesNotDependOnWallDirection) {
  Layout layout = openLayout({0.0, -0.01});
  addWall(layout, 0.5, 0.0, -0.5, 0.0);
  World world(layout, windless());
  world.step({0.02, 0.02});
  EXPECT_NEAR(world.x().x(), 0.02, kEps);
  EXPECT_NEAR(world.x().y(), -0.01, kEps);
}

TEST(Maze2dWorld, SlidesAlongSlopedWall) {
  Layout layout = openLayout({0.5, 0.49});
  addWall(layout, 0.0, 0.0, 1.0, 1.0);
  World world(layout, windless());
  // u_wall = (-1,-1)/sqrt2, u_wall.dx = -0.02/sqrt2, so dx = (0.01, 0.01).
  world.step({0.0, 0.02});
  EXPECT_NEAR(world.x().x(), 0.51, kEps);
  EXPECT_NEAR(world.x().y(), 0.50, kEps);
}

TEST(Maze2dWorld, StopsWhereTwoWallsAreCrossed) {
  for (bool horizontal_first : {true, false}) {
    Layout layout = openLayout({0.48, -0.01});
    if (horizontal_first) addWall(layout, -0.5, 0.0, 0.6, 0.0);
    addWall(layout, 0.49, -0.5, 0.49, 0.5);
    if (!horizontal_first) addWall(layout, -0.5, 0.0, 0.6, 0.0);
    World world(layout, windless());
    // Sliding along either wall still crosses the other one (Algorithm 7 line 7).
    world.step({0.02, 0.02});
    EXPECT_NEAR(world.x().x(), 0.48, kEps) << horizontal_first;
    EXPECT_NEAR(world.x().y(), -0.01, kEps) << horizontal_first;
  }
}

TEST(Maze2dWorld, GoalRewardIsPaidOnceAndEndsEpisode) {
  World world(openLayout({0.59, 0.0}), windless());
  // x' = (0.61, 0) is 0.14 < rho_g from the goal (0.75, 0).
  StepResult r = world.step({0.02, 0.0});
  EXPECT_TRUE(r.reached_goal);
  EXPECT_TRUE(r.done());
  EXPECT_NEAR(r.reward, 1.0 - 25.0 * 0.0004 * 0.01, kEps);

  r = world.step({0.02, 0.0});
  EXPECT_TRUE(r.reached_goal);
  EXPECT_NEAR(r.reward, -0.0001, kEps);

  world.reset();
  EXPECT_EQ(world.x(), Eigen::Vector2d(0.59, 0.0));
  EXPECT_DOUBLE_EQ(world.time(), 0.0);
  r = world.step({0.02, 0.0});
  EXPECT_NEAR(r.reward, 0.9999, kEps);
}

TEST(Maze2dWorld, OutOfPlanePenaltyEndsEpisode) {
  World world(openLayout({0.99, 0.0}), windless());
  const StepResult r = world.step({0.02, 0.0});
  EXPECT_TRUE(r.out_of_plane);
  EXPECT_FALSE(r.reached_goal);
  EXPECT_TRUE(r.done());
  EXPECT_NEAR(r.reward, -0.5 - 0.0001, kEps);
  EXPECT_NEAR(world.step({0.0, 0.0}).reward, 0.0, kEps);
}

TEST(Maze2dWorld, TimesOutAfterMaxTime) {
  WorldOptions o = windless();
  o.max_time = 0.05;
  World world(openLayout({0.0, 0.0}), o);
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(world.step({0.0, 0.0}).timed_out) << i;
  EXPECT_TRUE(world.step({0.0, 0.0}).timed_out);
  EXPECT_NEAR(world.time(), 0.06, kEps);
}

TEST(Maze2dWorld, BorderedLayoutKeepsRobotInPlane) {
  Layout layout = shippedLayout(10);
  layout.start = {0.9, 0.0};
  World world(layout);
  for (int i = 0; i < 50; ++i) {
    const StepResult r = world.step({0.03, 0.0});
    ASSERT_FALSE(r.out_of_plane) << i;
    ASSERT_LT(world.x().x(), 1.0) << i;
  }
}

TEST(Maze2dLayouts, ShippedLayoutsAreValid) {
  const auto layouts = shippedLayouts();
  const std::map<int, std::size_t> wall_counts{{0, 10}, {1, 10}, {2, 3}, {3, 1}, {4, 4}, {10, 14}};
  ASSERT_EQ(layouts.size(), wall_counts.size());
  for (const auto& [kind, count] : wall_counts) {
    ASSERT_EQ(layouts.count(kind), 1u) << kind;
    EXPECT_EQ(layouts.at(kind).walls.size(), count) << kind;
    EXPECT_TRUE(layouts.at(kind).validate().empty()) << kind;
  }
  const Wall& w = layouts.at(1).walls[6];
  EXPECT_EQ(w.p1, Eigen::Vector2d(0.1, 0.5));
  EXPECT_EQ(w.p2, Eigen::Vector2d(0.1, 0.0));
  EXPECT_EQ(layouts.at(0).start, Eigen::Vector2d(-0.8, 0.1));
  EXPECT_THROW(shippedLayout(5), std::out_of_range);
}

TEST(Maze2dLayouts, ValidateReportsZeroLengthWall) {
  Layout layout = shippedLayout(0);
  addWall(layout, 0.3, 0.3, 0.3, 0.3);
  const auto problems = layout.validate();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_TRUE(mentions(problems, "wall 10 has zero length"));
}

TEST(Maze2dLayouts, ValidateReportsStartOnWall) {
  Layout layout = shippedLayout(0);
  layout.start = {-0.6, 0.0};  // on wall 1, (-0.8,0)-(-0.4,0)
  const auto problems = layout.validate();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_TRUE(mentions(problems, "lies on wall 1"));
}

TEST(Maze2dLayouts, ValidateReportsStartOutsidePlane) {
  Layout layout = shippedLayout(3);
  layout.start = {1.2, 0.0};
  const auto problems = layout.validate();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_TRUE(mentions(problems, "outside the plane"));
}

TEST(Maze2dLayouts, ValidateReportsNonPositiveGoalRadius) {
  for (double radius : {0.0, -0.1}) {
    Layout layout = shippedLayout(3);
    layout.goal_radius = radius;
    const auto problems = layout.validate();
    ASSERT_EQ(problems.size(), 1u) << radius;
    EXPECT_TRUE(mentions(problems, "goal radius must be positive")) << radius;
  }
}

TEST(Maze2dLayouts, WorldRejectsInvalidLayout) {
  Layout layout = shippedLayout(3);
  layout.goal_radius = 0.0;
  EXPECT_THROW(World{layout}, std::invalid_argument);
}

}  // namespace
}  // namespace skygraph::maze2d
