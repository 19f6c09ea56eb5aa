// RandomActions: uniform over 0..size-1 (the random motions of section 2.3.3), from its own
// stream, and a clear failure with no action to pick.
#include "nodes/util/random_actions.h"

#include <gtest/gtest.h>

#include "engine/core/graph.h"
#include "engine/core/run_failure.h"
#include "nodes/register_all.h"

namespace skygraph {
namespace {

class Picker final : public Module {
 public:
  static NodeInfo info() { return {"TestPicker", "test", "Fires next, counts the actions."}; }
  OutPort<int> size{this, "size", &n, "."};
  Signal<Trigger> next{this, "next", "."};
  Slot<ActionIndex> action{this, "action", handler<&Picker::onAction>, "."};
  int n = 6;
  std::vector<long> counts = std::vector<long>(6, 0);

 private:
  void onAction(const ActionIndex& a) {
    ASSERT_GE(a.value, 0);
    ASSERT_LT(a.value, n);
    ++counts[static_cast<size_t>(a.value)];
  }
};

struct RandomActionsTest : ::testing::Test {
  NodeRegistry reg;
  std::unique_ptr<Graph> g;
  Picker* picker = nullptr;
  void SetUp() override {
    registerAllNodes(reg);
    reg.add<Picker>();
    g = std::make_unique<Graph>(reg, 3);
    picker = static_cast<Picker*>(&g->add(reg.create("TestPicker"), "picker"));
    g->add(reg.create("RandomActions"), "random");
    for (auto [f, t] : {std::pair{"picker.size", "random.size"},
                        {"picker.next", "random.next"},
                        {"random.action", "picker.action"}})
      ASSERT_EQ(g->connect(f, t), std::nullopt) << f << " -> " << t;
    g->resetAll();
  }
};

// 6000 picks of 6 actions: each count is binomial with mean 1000 and standard deviation
// sqrt(6000 / 6 * 5 / 6) = 28.9; 150 is more than 5 of them.
TEST_F(RandomActionsTest, EveryActionIsPickedAboutEquallyOften) {
  for (int k = 0; k < 6000; ++k) picker->next.emit();
  for (size_t a = 0; a < 6; ++a) EXPECT_NEAR(picker->counts[a], 1000, 150) << "action " << a;
}

TEST_F(RandomActionsTest, NoActionsToPickFromStopsTheRunNamingTheSize) {
  picker->n = 0;
  try {
    picker->next.emit();
    FAIL() << "expected a RunFailure";
  } catch (const RunFailure& f) {
    EXPECT_EQ(f.moduleId(), "random");
    EXPECT_NE(std::string(f.what()).find("there are no actions to pick from (size 0)"),
              std::string::npos)
        << f.what();
  }
}

}  // namespace
}  // namespace skygraph
