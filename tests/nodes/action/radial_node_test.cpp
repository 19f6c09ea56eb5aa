// The RadialActions and RadialWires nodes as a graph drives them: each action's command of eqs.
// 4.18-4.20 worked by hand for N = 16, held for T_R = 0.1 s (ten 10 ms steps), then action_end.
#include "nodes/action/radial_node.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/graph.h"
#include "engine/core/run_failure.h"
#include "nodes/fa/wire_set.h"
#include "tests/support/test_registry.h"
#include "tests/support/vectors.h"

namespace skygraph {
namespace {

class RadialDriver final : public Module {
 public:
  static NodeInfo info() { return {"TestRadialDriver", "test", "Drives a radial action node."}; }
  Signal<StepInfo> step{this, "step", "."};
  Signal<ActionIndex> act{this, "act", "."};
  Signal<Eigen::VectorXd> wire{this, "wire", "."};
  Slot<Trigger> ended{this, "ended", handler<&RadialDriver::onEnded>, "."};
  int ends = 0;

 private:
  void onEnded() { ++ends; }
};

struct RadialNodeTest : ::testing::Test {
  NodeRegistry reg;
  std::unique_ptr<Graph> g;
  RadialDriver* d = nullptr;

  void build(const char* type, const char* execute_from) {
    registerAllNodes(reg);
    reg.add<RadialDriver>();
    g = std::make_unique<Graph>(reg, 1);
    d = static_cast<RadialDriver*>(&g->add(reg.create("TestRadialDriver"), "d"));
    g->add(reg.create(type), "radial");
    for (auto [f, t] : {std::pair{"d.step", "radial.control_step"},
                        {execute_from, "radial.execute"},
                        {"radial.action_end", "d.ended"}})
      ASSERT_EQ(g->connect(f, t), std::nullopt) << f << " -> " << t;
    g->resetAll();
  }
  Eigen::VectorXd stepAndCommand(int s) {
    d->step.emit({0, s, 0.01 * s, 0.01});
    return static_cast<OutPort<Eigen::VectorXd>*>(g->findPort("radial.command"))->get();
  }
};

// Action a moves along (-sin(a 2pi/16), cos(a 2pi/16)) at u_max = 0.03 per step: action 1 is
// 0.03 (-sin(pi/8), cos(pi/8)) = (-0.0114805, 0.0277164), action 4 is (-0.03, 0).
TEST_F(RadialNodeTest, EachActionIsItsDirectionAtUMaxForTenSteps) {
  build("RadialActions", "d.act");
  EXPECT_EQ(static_cast<OutPort<int>*>(g->findPort("radial.size"))->get(), 16);
  d->act.emit({1});
  for (int s = 0; s < 10; ++s) {
    const Eigen::VectorXd u = stepAndCommand(s);
    EXPECT_NEAR(u(0), -0.03 * 0.38268343236508978, 1e-15) << "step " << s;
    EXPECT_NEAR(u(1), 0.03 * 0.92387953251128674, 1e-15) << "step " << s;
  }
  EXPECT_EQ(d->ends, 0);
  // The eleventh step finds the 0.1 s over: action_end, and no command until the next action.
  EXPECT_EQ(stepAndCommand(10), test::vec({0, 0}));
  EXPECT_EQ(d->ends, 1);
  d->act.emit({4});
  EXPECT_TRUE(stepAndCommand(11).isApprox(test::vec({-0.03, 0}), 1e-15));
  EXPECT_EQ(d->ends, 1);
}

TEST_F(RadialNodeTest, AnActionOutsideTheSetStopsTheRunNamingIt) {
  build("RadialActions", "d.act");
  try {
    d->act.emit({16});
    FAIL() << "expected a RunFailure";
  } catch (const RunFailure& f) {
    EXPECT_EQ(f.moduleId(), "radial");
    EXPECT_NE(std::string(f.what()).find("action 16 is outside 0..15"), std::string::npos)
        << f.what();
  }
}

// WF_16 (eq. 4.20): the command is u_max U; wire i starts on direction i.
TEST_F(RadialNodeTest, WiresMoveAtUMaxTimesUAndStartOnTheDirections) {
  build("RadialWires", "d.wire");
  const fa::WireSet& wires = static_cast<OutPort<fa::WireSet>*>(g->findPort("radial.wires"))->get();
  ASSERT_EQ(wires.count, 16);
  ASSERT_EQ(wires.dimension, 2);
  Eigen::VectorXd U(2);
  wires.initialize(4, U);
  EXPECT_TRUE(U.isApprox(test::vec({-1, 0}), 1e-15)) << U.transpose();
  d->wire.emit(test::vec({0.5, -0.25}));
  EXPECT_TRUE(stepAndCommand(0).isApprox(test::vec({0.015, -0.0075}), 1e-15));
  for (int s = 1; s < 10; ++s) stepAndCommand(s);
  EXPECT_EQ(d->ends, 0);
  stepAndCommand(10);
  EXPECT_EQ(d->ends, 1);
}

}  // namespace
}  // namespace skygraph
