// The DCOB node in a graph, on three BFs worked by hand: centers (0, 0), (1, 0), (2, 0) with
// Sigma = 0.01 I (a 3 x 1 grid, no noise), I = {0.3}, so action k aims at BF k. From x = (0.2, 0.1)
// action 2 has distance |(1.8, -0.1)|_inf = 1.8 and T_f = 0.3 * 1.8 = 0.54 s (eq. 4.3). Every
// BF's nearest neighbour is 1 away (d_n = 1, eqs. 4.4-4.5), so D_n = sum phi = 1 < 1.8 and
// the action is abbreviated to T_n = 1 / 1.8 * 0.54 = 0.3 s (eqs. 4.7-4.8): 30 steps of 10 ms.
// The displacement command (eq. 4.14) is q^d(t + dt) - x with q^d of eqs. 4.1-4.2: at the first
// step, (1.8, -0.1) (3s - 3s^2 + s^3) with s = 0.01 / 0.54.
#include "nodes/action/dcob_node.h"

#include <gtest/gtest.h>

#include "engine/core/graph.h"
#include "engine/core/run_failure.h"
#include "tests/support/test_registry.h"
#include "tests/support/vectors.h"

namespace skygraph {
namespace {

class DcobDriver final : public Module {
 public:
  static NodeInfo info() { return {"TestDcobDriver", "test", "Drives a DCOB node."}; }
  Eigen::VectorXd x = test::vec({0.2, 0.1});
  OutPort<Eigen::VectorXd> state{this, "state", &x, "."};
  Signal<StepInfo> step{this, "step", "."};
  Signal<ActionIndex> act{this, "act", "."};
  Slot<Trigger> ended{this, "ended", handler<&DcobDriver::onEnded>, "."};
  int ends = 0;

 private:
  void onEnded() { ++ends; }
};

struct DcobNodeTest : ::testing::Test {
  NodeRegistry reg;
  std::unique_ptr<Graph> g;
  DcobDriver* d = nullptr;

  void SetUp() override {
    registerAllNodes(reg);
    reg.add<DcobDriver>();
    g = std::make_unique<Graph>(reg, 1);
    d = static_cast<DcobDriver*>(&g->add(reg.create("TestDcobDriver"), "d"));
    auto bf = reg.create("NGnet");
    for (auto [name, value] : {std::pair{"min", "[0, 0]"},
                               {"max", "[2, 0]"},
                               {"counts", "[3, 1]"},
                               {"noise_center", "0"},
                               {"noise_inverse_variance", "0"},
                               {"noise_inverse_covariance", "0"}})
      ASSERT_EQ(bf->param(name)->set(Json::parse(value)), std::nullopt) << name;
    ASSERT_TRUE(bf->configure().empty());
    g->add(std::move(bf), "bf");
    auto dcob = reg.create("DCOB");
    ASSERT_TRUE(dcob->configure().empty());
    g->add(std::move(dcob), "dcob");
    for (auto [f, t] : {std::pair{"d.state", "bf.state"},
                        {"d.state", "dcob.state"},
                        {"bf.features", "dcob.features"},
                        {"bf.bfs", "dcob.bfs"},
                        {"d.step", "dcob.control_step"},
                        {"d.act", "dcob.execute"},
                        {"dcob.action_end", "d.ended"}})
      ASSERT_EQ(g->connect(f, t), std::nullopt) << f << " -> " << t;
    g->resetAll();
  }
  Eigen::VectorXd stepAndCommand(int s) {
    d->step.emit({0, s, 0.01 * s, 0.01});
    return static_cast<OutPort<Eigen::VectorXd>*>(g->findPort("dcob.command"))->get();
  }
};

TEST_F(DcobNodeTest, OneActionPerBfAndInterval) {
  EXPECT_EQ(static_cast<OutPort<int>*>(g->findPort("dcob.size"))->get(), 3);
}

TEST_F(DcobNodeTest, TheFirstCommandFollowsTheCubicTowardsTheTargetBf) {
  d->act.emit({2});
  const Eigen::VectorXd u = stepAndCommand(0);
  ASSERT_EQ(u.size(), 2);
  EXPECT_NEAR(u(0), 0.098159579332, 1e-11);
  EXPECT_NEAR(u(1), -0.005453309963, 1e-11);
}

TEST_F(DcobNodeTest, AnActionFartherThanItsNeighbourIsAbbreviatedToThirtySteps) {
  d->act.emit({2});
  for (int s = 0; s < 30; ++s) stepAndCommand(s);
  EXPECT_EQ(d->ends, 0);
  EXPECT_EQ(stepAndCommand(30), test::vec({0, 0}));
  EXPECT_EQ(d->ends, 1);
}

TEST_F(DcobNodeTest, AnActionOutsideTheSetStopsTheRunNamingIt) {
  try {
    d->act.emit({3});
    FAIL() << "expected a RunFailure";
  } catch (const RunFailure& f) {
    EXPECT_EQ(f.moduleId(), "dcob");
    EXPECT_NE(std::string(f.what()).find("action 3 is outside 0..2"), std::string::npos)
        << f.what();
  }
}

}  // namespace
}  // namespace skygraph
