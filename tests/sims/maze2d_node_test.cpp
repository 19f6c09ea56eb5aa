// The Maze2D node as a graph runs it, on an open, windless plane where every step is worked by
// hand: start (0, 0), goal (0.5, 0) with radius 0.15, a constant command each 0.01 s step.
// Eq. 2.14's step cost is 25 |u~|^2 0.01, with u~ clamped to |u~| <= 0.03 (algorithm 7, line 1).
#include "sims/maze2d/maze2d_node.h"

#include <gtest/gtest.h>

#include "engine/file/graph_file.h"
#include "engine/run/episode_loop.h"
#include "nodes/register_all.h"
#include "tests/support/vectors.h"

namespace skygraph {
namespace {

class Push final : public Module {
 public:
  static NodeInfo info() { return {"TestPush", "test", "A constant 2-D command."}; }
  OutPort<Eigen::VectorXd> out{this, "out", &u, "."};
  Eigen::VectorXd u = Eigen::Vector2d::Zero();
};

struct Maze2DNodeTest : ::testing::Test {
  NodeRegistry reg;
  LoadResult r;
  EpisodeLoop* loop = nullptr;

  void SetUp() override {
    registerAllNodes(reg);
    reg.add<Push>();
    r = loadGraphText(R"({"skygraph": 1, "nodes": [
        {"id": "loop", "type": "EpisodeLoop", "params": {"dt": 0.01}},
        {"id": "maze", "type": "Maze2D", "params": {"open_plane": true, "windless": true,
            "start": [0, 0], "goal": [0.5, 0], "goal_radius": 0.15}},
        {"id": "push", "type": "TestPush"}],
      "links": [
        {"from": "loop.episode_start", "to": "maze.episode_start"},
        {"from": "loop.control_step", "to": "maze.control_step"},
        {"from": "push.out", "to": "maze.command"},
        {"from": "maze.reward", "to": "loop.reward"},
        {"from": "maze.end", "to": "loop.end_episode"}]})",
                      "maze.json", ".", reg);
    ASSERT_TRUE(r.ok()) << formatProblems(r.problems);
    r.graph->resetAll();
    loop = static_cast<EpisodeLoop*>(r.graph->find("loop"));
  }
  EpisodeResult run(double u1, double u2) {
    static_cast<Push*>(r.graph->find("push"))->u = test::vec({u1, u2});
    return loop->runEpisode(0);
  }
  Eigen::VectorXd state() {
    return static_cast<OutPort<Eigen::VectorXd>*>(r.graph->findPort("maze.state"))->get();
  }
};

// 0.02 per step: inside the goal once 0.5 - 0.02 n < 0.15, at n = 18 (x = 0.36). Return:
// 1 - 18 * 25 * 0.02^2 * 0.01 = 1 - 18e-4.
TEST_F(Maze2DNodeTest, ReachingTheGoalPaysOnceAndEndsTheEpisode) {
  const EpisodeResult e = run(0.02, 0);
  EXPECT_EQ(e.end_reason, "goal");
  EXPECT_EQ(e.steps, 18);
  EXPECT_NEAR(e.total_return, 1 - 18e-4, 1e-12);
  EXPECT_NEAR(state()(0), 0.36, 1e-12);
  EXPECT_NEAR(state()(1), 0.0, 1e-15);
}

// 0.04 is clamped to 0.03: the goal at n = 12 (x = 0.36), each step costing 25 * 0.03^2 * 0.01.
TEST_F(Maze2DNodeTest, TheCommandIsClampedToUMax) {
  const EpisodeResult e = run(0.04, 0);
  EXPECT_EQ(e.steps, 12);
  EXPECT_NEAR(e.total_return, 1 - 12 * 2.25e-4, 1e-12);
}

// Leftwards at 0.03: outside the plane [-1, 1]^2 at n = 34 (x = -1.02), with the 0.5 penalty.
TEST_F(Maze2DNodeTest, LeavingThePlanePaysThePenaltyAndEndsTheEpisode) {
  const EpisodeResult e = run(-0.03, 0);
  EXPECT_EQ(e.end_reason, "out_of_plane");
  EXPECT_EQ(e.steps, 34);
  EXPECT_NEAR(e.total_return, -0.5 - 34 * 2.25e-4, 1e-12);
  // The next episode starts again at the start.
  EXPECT_EQ(run(0.02, 0).steps, 18);
}

// Standing still: the episode ends at max_time, at the first step past 12 s (the thesis's
// t > 12 s), n = 1201, with no cost.
TEST_F(Maze2DNodeTest, StandingStillEndsAtMaxTime) {
  const EpisodeResult e = run(0, 0);
  EXPECT_EQ(e.end_reason, "max_time");
  EXPECT_EQ(e.steps, 1201);
  EXPECT_EQ(e.total_return, 0.0);
}

}  // namespace
}  // namespace skygraph
