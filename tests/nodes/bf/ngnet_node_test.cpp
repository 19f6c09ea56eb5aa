// The NGnet node in a graph: a 3 x 1 grid without noise puts its centers at (0, 0), (1, 0) and
// (2, 0) with Sigma = 0.01 I (inverse_variance 100); its features follow the state it reads and
// the BFs a checkpoint restores. Worked by hand: at x = (0.5, 0) BFs 0 and 1 are 0.5 away and
// BF 2 is 1.5 away, so phi = (1, 1, exp(-100)) / (2 + exp(-100)) (eq. 2.4).
#include "nodes/bf/ngnet_node.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/graph.h"
#include "engine/core/run_failure.h"
#include "tests/support/test_registry.h"
#include "tests/support/vectors.h"

namespace skygraph {
namespace {

class StateSource final : public Module {
 public:
  static NodeInfo info() { return {"TestStateSource", "test", "A state to read."}; }
  Eigen::VectorXd x = test::vec({0.5, 0});
  OutPort<Eigen::VectorXd> state{this, "state", &x, "."};
};

struct NGnetNodeTest : ::testing::Test {
  NodeRegistry reg;
  std::unique_ptr<Graph> g;
  StateSource* src = nullptr;
  NGnetNode* bf = nullptr;

  void SetUp() override {
    registerAllNodes(reg);
    reg.add<StateSource>();
    g = std::make_unique<Graph>(reg, 1);
    src = static_cast<StateSource*>(&g->add(reg.create("TestStateSource"), "src"));
    auto m = reg.create("NGnet");
    for (auto [name, value] : {std::pair{"min", "[0, 0]"},
                               {"max", "[2, 0]"},
                               {"counts", "[3, 1]"},
                               {"noise_center", "0"},
                               {"noise_inverse_variance", "0"},
                               {"noise_inverse_covariance", "0"}})
      ASSERT_EQ(m->param(name)->set(Json::parse(value)), std::nullopt) << name;
    ASSERT_TRUE(m->configure().empty());
    bf = static_cast<NGnetNode*>(&g->add(std::move(m), "bf"));
    ASSERT_EQ(g->connect("src.state", "bf.state"), std::nullopt);
  }
};

TEST_F(NGnetNodeTest, ReadingTheBfsBeforeTheRunFailsClearly) {
  try {
    bf->bfs.get();
    FAIL() << "expected a RunFailure";
  } catch (const RunFailure& f) {
    EXPECT_NE(std::string(f.what()).find("the basis functions are read before the run started"),
              std::string::npos)
        << f.what();
  }
}

TEST_F(NGnetNodeTest, TheGridAndItsFeaturesByHand) {
  g->resetAll();
  EXPECT_EQ(bf->size.get(), 3);
  const bf::NGnet& net = bf->bfs.get();
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(net.bfs()[static_cast<size_t>(k)].mu, test::vec({static_cast<double>(k), 0}));
    EXPECT_TRUE(net.bfs()[static_cast<size_t>(k)].sigma.isApprox(Eigen::Matrix2d::Identity() * 0.01,
                                                                 1e-15));
  }
  const double tail = std::exp(-100.0);
  Eigen::VectorXd phi = bf->features.get();
  EXPECT_NEAR(phi(0), 1 / (2 + tail), 1e-15);
  EXPECT_NEAR(phi(1), 1 / (2 + tail), 1e-15);
  EXPECT_NEAR(phi(2), tail / (2 + tail), 1e-50);
  // A new state, new features: at (1, 0) BF 1 holds 1 / (1 + 2 exp(-50)).
  src->x = test::vec({1, 0});
  phi = bf->features.get();
  EXPECT_NEAR(phi(1), 1 / (1 + 2 * std::exp(-50.0)), 1e-15);
  EXPECT_NEAR(phi(0), std::exp(-50.0) / (1 + 2 * std::exp(-50.0)), 1e-30);
}

// A checkpoint's BFs replace the allocated ones, and the features follow them at once, also at
// the state they were last computed for: centers shifted by +1 put x = (1, 0) on BF 0.
TEST_F(NGnetNodeTest, RestoredBfsGiveTheirFeaturesAtTheSameState) {
  g->resetAll();
  src->x = test::vec({1, 0});
  EXPECT_NEAR(bf->features.get()(1), 1.0, 1e-15);
  Json saved;
  bf->saveState(saved);
  for (Json& b : saved["bfs"]) b["mu"][0] = b["mu"][0].get<double>() + 1;
  bf->loadState(saved);
  EXPECT_EQ(bf->bfs.get().bfs()[0].mu, test::vec({1, 0}));
  EXPECT_NEAR(bf->features.get()(0), 1.0, 1e-15);
  EXPECT_NEAR(bf->features.get()(1), 0.0, 1e-15);
}

TEST_F(NGnetNodeTest, AStateOfAnotherSizeStopsTheRunNamingBoth) {
  src->x = test::vec({1, 0, 0});
  try {
    g->resetAll();
    FAIL() << "expected a RunFailure";
  } catch (const RunFailure& f) {
    EXPECT_NE(std::string(f.what()).find("the BFs have dimension 2, but `state` has 3 values"),
              std::string::npos)
        << f.what();
  }
}

}  // namespace
}  // namespace skygraph
