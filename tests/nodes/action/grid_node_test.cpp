#include "nodes/action/grid_node.h"

#include <gtest/gtest.h>

#include "engine/core/graph.h"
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

TEST(GridNode, EvenNGridIsRefusedAtLoadTime) {
  auto m = test::registry().create("GridActions");
  ASSERT_EQ(m->param("n_grid")->set(Json(4)), std::nullopt);
  const auto problems = m->configure();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].param, "n_grid");
}

}  // namespace
}  // namespace skygraph
