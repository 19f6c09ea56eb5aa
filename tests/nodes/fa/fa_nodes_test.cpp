// The approximator nodes in a graph: LinearQ sized from its ports (|phi| x |A| parameters, the
// thesis's layout), WireFitting from its action node's wires, and both saved to and restored
// from a checkpoint's state, refusing a state of the wrong size.
#include "nodes/fa/fa_nodes.h"

#include <gtest/gtest.h>

#include "engine/core/graph.h"
#include "engine/core/run_failure.h"
#include "nodes/fa/wire_set.h"
#include "tests/support/test_registry.h"
#include "tests/support/vectors.h"

namespace skygraph {
namespace {

class Sizes final : public Module {
 public:
  static NodeInfo info() { return {"TestSizes", "test", "Feature and action counts, wires."}; }
  int features = 3, actions = 2;
  fa::WireSet wire_set;
  OutPort<int> feature_count{this, "feature_count", &features, "."};
  OutPort<int> action_count{this, "action_count", &actions, "."};
  OutPort<fa::WireSet> wires{this, "wires", &wire_set, "."};
};

struct FaNodesTest : ::testing::Test {
  NodeRegistry reg;
  std::unique_ptr<Graph> g;
  Sizes* sizes = nullptr;
  void build(const char* type) {
    registerAllNodes(reg);
    reg.add<Sizes>();
    g = std::make_unique<Graph>(reg, 1);
    sizes = static_cast<Sizes*>(&g->add(reg.create("TestSizes"), "sizes"));
    g->add(reg.create(type), "q");
    ASSERT_EQ(g->connect("sizes.feature_count", "q.feature_count"), std::nullopt);
    if (std::string(type) == "LinearQ")
      ASSERT_EQ(g->connect("sizes.action_count", "q.action_count"), std::nullopt);
    else
      ASSERT_EQ(g->connect("sizes.wires", "q.wires"), std::nullopt);
  }
  fa::ActionValueFunction* avf() {
    return static_cast<OutPort<fa::ActionValueFunction*>*>(g->findPort("q.avf"))->get();
  }
};

TEST_F(FaNodesTest, LinearQHasOneBlockOfThetaPerActionAndRestoresItsState) {
  build("LinearQ");
  g->resetAll();
  fa::ActionValueFunction* q = avf();
  ASSERT_TRUE(q);
  EXPECT_EQ(q->parameterSize(), 6);
  EXPECT_EQ(q->choiceCount(), 2);
  q->parameters() << 1, 2, 3, -1, 0.5, 2;
  // Q(phi, 1) = -0.2 + 0.15 + 1.0 for phi = (0.2, 0.3, 0.5).
  EXPECT_NEAR(q->value(test::vec({0.2, 0.3, 0.5}), {1}), 0.95, 1e-15);
  Json saved;
  g->find("q")->saveState(saved);
  g->resetAll();
  EXPECT_TRUE(avf()->parameters().isZero());
  g->find("q")->loadState(saved);
  EXPECT_EQ(avf()->parameters(), test::vec({1, 2, 3, -1, 0.5, 2}));

  Json wrong = {{"parameters", {1, 2, 3, 4, 5}}};
  try {
    g->find("q")->loadState(wrong);
    FAIL() << "expected a RunFailure";
  } catch (const RunFailure& f) {
    EXPECT_NE(std::string(f.what()).find("checkpoint holds 5 parameters, the approximator 6"),
              std::string::npos)
        << f.what();
  }
}

// Wire-fitting's theta holds, per wire, the weights of its q_i (one per feature) and its U_i,
// which starts where the action node puts it.
TEST_F(FaNodesTest, WireFittingTakesItsWiresFromTheActionNode) {
  build("WireFitting");
  sizes->wire_set.count = 2;
  sizes->wire_set.dimension = 2;
  sizes->wire_set.initialize = [](int i, Eigen::Ref<Eigen::VectorXd> U) {
    U = test::vec({i == 0 ? 0.5 : -0.5, 0.25});
  };
  g->resetAll();
  fa::ActionValueFunction* q = avf();
  ASSERT_TRUE(q);
  EXPECT_EQ(q->choiceCount(), 2);
  EXPECT_EQ(q->actionDimension(), 2);
  EXPECT_EQ(q->parameterSize(), 2 * (3 + 2));
  Eigen::VectorXd U;
  q->choiceAction(1, U);
  EXPECT_EQ(U, test::vec({-0.5, 0.25}));
}

TEST_F(FaNodesTest, WireFittingWithoutWiresStopsNamingWhy) {
  build("WireFitting");
  try {
    g->resetAll();
    FAIL() << "expected a RunFailure";
  } catch (const RunFailure& f) {
    EXPECT_EQ(f.moduleId(), "q");
    EXPECT_NE(std::string(f.what()).find("the action node offers no wires"), std::string::npos)
        << f.what();
  }
}

}  // namespace
}  // namespace skygraph
