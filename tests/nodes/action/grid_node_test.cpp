#include "nodes/action/grid_node.h"

#include <gtest/gtest.h>

#include "engine/core/graph.h"
#include "nodes/fa/wire_set.h"
#include "tests/support/test_registry.h"
#include "tests/support/vectors.h"

namespace skygraph {
namespace {

// Plays the environment and the learner around an action node.
class Driver final : public Module {
 public:
  static NodeInfo info() { return {"TestDriver", "test", "Drives an action node."}; }
  Eigen::VectorXd x_ = test::vec({0.1, -0.2, 0.5, 1.0});  // two joint angles, two velocities
  OutPort<Eigen::VectorXd> state{this, "state", &x_, "."};
  Signal<StepInfo> step{this, "step", "."};
  Signal<ActionIndex> act{this, "act", "."};
  Slot<Trigger> ended{this, "ended", handler<&Driver::onEnded>, "."};
  int ends = 0;

 private:
  void onEnded() { ++ends; }
};

struct GridNodeTest : ::testing::Test {
  NodeRegistry reg;
  std::unique_ptr<Graph> g;
  Driver* d = nullptr;
  GridActionsNode* grid = nullptr;

  void SetUp() override {
    registerAllNodes(reg);
    reg.add<Driver>();
    g = std::make_unique<Graph>(reg, 1);
    d = static_cast<Driver*>(&g->add(reg.create("TestDriver"), "d"));
    auto m = reg.create("GridActions");
    ASSERT_EQ(m->param("cp")->set(Json::parse("[[1,0,0,0],[0,1,0,0]]")), std::nullopt);
    ASSERT_EQ(m->param("cd")->set(Json::parse("[[0,0,1,0],[0,0,0,1]]")), std::nullopt);
    ASSERT_TRUE(m->configure().empty());
    grid = static_cast<GridActionsNode*>(&g->add(std::move(m), "grid"));
    for (auto [f, t] : {std::pair{"d.state", "grid.state"}, {"d.step", "grid.control_step"},
                        {"d.act", "grid.execute"}, {"grid.action_end", "d.ended"}})
      ASSERT_EQ(g->connect(f, t), std::nullopt);
    g->resetAll();
  }
};

TEST_F(GridNodeTest, SizeIsNGridToTheNumberOfJoints) { EXPECT_EQ(grid->size.get(), 9); }

TEST_F(GridNodeTest, PdCommandOfEq429) {
  // Action 5 = levels (+1, 0) with the first joint fastest: dq = (pi/12, 0).
  d->act.emit({5});
  d->step.emit({0, 0, 0.0, 0.01});
  const double dphi = 3.14159265358979323846 / 12;
  const Eigen::VectorXd& u = grid->command.get();
  ASSERT_EQ(u.size(), 2);
  EXPECT_NEAR(u[0], 5.0 * dphi - 1.6 * 0.5, 1e-12);
  EXPECT_NEAR(u[1], 5.0 * 0.0 - 1.6 * 1.0, 1e-12);
}

TEST_F(GridNodeTest, ActionLastsTenStepsOf10ms) {
  d->act.emit({4});
  for (int s = 0; s < 10; ++s) d->step.emit({0, s, 0.01 * s, 0.01});
  EXPECT_EQ(d->ends, 0);
  d->step.emit({0, 10, 0.1, 0.01});
  EXPECT_EQ(d->ends, 1);
}

// WF3 and WF5 (section 2.2.2): each U_i stays within wire_radius of its grid point, in units
// where the grid spans [-1, 1] per joint: 0.4 dphi for Grid3, 0.8 dphi for Grid5.
TEST(GridNode, GridWiresStayInABallAroundTheirGridPoint) {
  NodeRegistry reg;
  registerAllNodes(reg);
  reg.add<Driver>();
  const double dphi = 0.2617993877991494;
  for (int n_grid : {3, 5}) {
    Graph g(reg, 1);
    g.add(reg.create("TestDriver"), "d");
    auto m = reg.create("GridWires");
    ASSERT_EQ(m->param("cp")->set(Json::parse("[[1,0,0,0],[0,1,0,0]]")), std::nullopt);
    ASSERT_EQ(m->param("n_grid")->set(Json(n_grid)), std::nullopt);
    ASSERT_TRUE(m->configure().empty());
    auto* wires = static_cast<GridWiresNode*>(&g.add(std::move(m), "wf"));
    ASSERT_EQ(g.connect("d.state", "wf.state"), std::nullopt);
    g.resetAll();
    const fa::WireSet& w = wires->wires.get();
    ASSERT_EQ(w.count, n_grid * n_grid);
    ASSERT_TRUE(w.constrain);
    const double radius = 0.4 * (n_grid - 1) / 2 * dphi;
    for (int i : {0, w.count / 2, w.count - 1}) {
      Eigen::VectorXd centre(2);
      w.initialize(i, centre);
      // Moved 3 radii away along (3, 4)/5: back onto the ball, in the same direction.
      Eigen::VectorXd U = centre + 3 * radius * test::vec({0.6, 0.8});
      w.constrain(i, U);
      EXPECT_NEAR((U - centre).norm(), radius, 1e-12) << n_grid << " " << i;
      EXPECT_TRUE((U - centre).normalized().isApprox(test::vec({0.6, 0.8}), 1e-12));
      // Inside the ball: left alone.
      const Eigen::VectorXd inside = centre + 0.5 * radius * test::vec({-1, 0});
      U = inside;
      w.constrain(i, U);
      EXPECT_EQ(U, inside);
    }
  }
  // constrain_wires false: free wires, as before.
  Graph g(reg, 1);
  g.add(reg.create("TestDriver"), "d");
  auto m = reg.create("GridWires");
  ASSERT_EQ(m->param("cp")->set(Json::parse("[[1,0,0,0],[0,1,0,0]]")), std::nullopt);
  ASSERT_EQ(m->param("constrain_wires")->set(Json(false)), std::nullopt);
  auto* wires = static_cast<GridWiresNode*>(&g.add(std::move(m), "wf"));
  ASSERT_EQ(g.connect("d.state", "wf.state"), std::nullopt);
  g.resetAll();
  EXPECT_FALSE(wires->wires.get().constrain);
}

TEST(GridNode, EvenNGridIsRefusedAtLoadTime) {
  auto m = test::registry().create("GridActions");
  ASSERT_EQ(m->param("n_grid")->set(Json(4)), std::nullopt);
  const auto problems = m->configure();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].param, "n_grid");
}

}  // namespace
}  // namespace skygraph
