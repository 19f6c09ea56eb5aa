#include <gtest/gtest.h>

#include "engine/core/graph.h"
#include "engine/core/link_check.h"
#include "engine/core/run_failure.h"
#include "tests/support/test_registry.h"

namespace skygraph {
namespace {

// Modules made for these tests only: a source of values and events, and a sink that records.
class Source final : public Module {
 public:
  static NodeInfo info() { return {"TestSource", "test", "Values and events for port tests."}; }
  double value_ = 1.5;
  Eigen::VectorXd vec_ = Eigen::VectorXd::Constant(3, 2.0);
  int computed_calls_ = 0;
  OutPort<double> value{this, "value", &value_, "A real."};
  OutPort<Eigen::VectorXd> vec{this, "vec", &vec_, "A vector."};
  OutPort<double> computed{this, "computed", &Source::compute, "Computed on each pull."};
  Signal<double> fire{this, "fire", "Sends a real."};
  Signal<Trigger> ping{this, "ping", "Sends nothing."};

 private:
  double twice_ = 0;
  const double& compute() {
    ++computed_calls_;
    twice_ = 2 * value_;
    return twice_;
  }
};

class Sink final : public Module {
 public:
  static NodeInfo info() { return {"TestSink", "test", "Records what reaches it."}; }
  InPort<double> value{this, "value", "A real.", {.required = false}};
  InPort<Eigen::VectorXd> vec{this, "vec", "A vector.", {.required = false}};
  InPort<int> count{this, "count", "An integer.", {.required = false}};
  MultiInPort<double> many{this, "many", "Several reals.", {.required = false}};
  Slot<double> take{this, "take", handler<&Sink::onTake>, "Takes a real."};
  Slot<Trigger> any{this, "any", handler<&Sink::onAny>, "Takes any signal."};
  std::vector<std::string>* log = nullptr;
  std::vector<double> taken;
  int anys = 0;

 private:
  void onTake(const double& v) {
    taken.push_back(v);
    if (log) log->push_back(id() + ".take");
  }
  void onAny() {
    ++anys;
    if (log) log->push_back(id() + ".any");
  }
};

struct Fixture : ::testing::Test {
  NodeRegistry reg;
  std::unique_ptr<Graph> g;
  Source* src = nullptr;
  Sink* a = nullptr;
  Sink* b = nullptr;
  void SetUp() override {
    reg.add<Source>();
    reg.add<Sink>();
    g = std::make_unique<Graph>(reg, 1);
    src = static_cast<Source*>(&g->add(reg.create("TestSource"), "src"));
    a = static_cast<Sink*>(&g->add(reg.create("TestSink"), "a"));
    b = static_cast<Sink*>(&g->add(reg.create("TestSink"), "b"));
  }
};

using PortTest = Fixture;

TEST_F(PortTest, PullReturnsTheOutPortsValueByReference) {
  ASSERT_EQ(g->connect("src.value", "a.value"), std::nullopt);
  ASSERT_EQ(g->connect("src.vec", "a.vec"), std::nullopt);
  EXPECT_EQ(&a->value.get(), &src->value_);  // no copy
  EXPECT_EQ(&a->vec.get(), &src->vec_);
  src->value_ = -4;
  EXPECT_EQ(a->value.get(), -4);
}

TEST_F(PortTest, ComputedOutPortIsCalledOnEachPull) {
  ASSERT_EQ(g->connect("src.computed", "a.value"), std::nullopt);
  EXPECT_EQ(a->value.get(), 3.0);
  src->value_ = 5;
  EXPECT_EQ(a->value.get(), 10.0);
  EXPECT_EQ(src->computed_calls_, 2);
}

TEST_F(PortTest, SignalCallsSlotsInLinkOrderWithPayload) {
  std::vector<std::string> log;
  a->log = b->log = &log;
  ASSERT_EQ(g->connect("src.fire", "b.take"), std::nullopt);
  ASSERT_EQ(g->connect("src.fire", "a.take"), std::nullopt);
  ASSERT_EQ(g->connect("src.fire", "a.any"), std::nullopt);
  src->fire.emit(2.5);
  EXPECT_EQ(log, (std::vector<std::string>{"b.take", "a.take", "a.any"}));
  EXPECT_EQ(a->taken, std::vector<double>{2.5});
  EXPECT_EQ(b->taken, std::vector<double>{2.5});
}

TEST_F(PortTest, TriggerSlotTakesAnySignalButTypedSlotDoesNot) {
  EXPECT_EQ(g->connect("src.ping", "a.any"), std::nullopt);
  auto err = g->connect("src.ping", "a.take");
  ASSERT_TRUE(err);
  EXPECT_EQ(*err,
            "cannot link 'src.ping' (signal trigger) to 'a.take' (slot real): types differ "
            "(trigger vs real)");
  src->ping.emit();
  EXPECT_EQ(a->anys, 1);
}

TEST_F(PortTest, TypeMismatchNamesBothPortsAndTypes) {
  auto err = g->connect("src.value", "a.count");
  ASSERT_TRUE(err);
  EXPECT_EQ(*err,
            "cannot link 'src.value' (out real) to 'a.count' (in int): types differ (real vs int)");
  EXPECT_TRUE(g->links().empty());
}

TEST_F(PortTest, DirectionAndKindAreChecked) {
  auto backwards = g->connect(*a->port("value"), *src->port("value"));
  ASSERT_TRUE(backwards);
  EXPECT_NE(backwards->find("a link must start at an out-port or a signal"), std::string::npos);
  auto data_to_slot = g->connect("src.value", "a.take");
  ASSERT_TRUE(data_to_slot);
  EXPECT_NE(data_to_slot->find("a data out-port links to a data in-port, not to a slot"),
            std::string::npos);
  auto signal_to_data = g->connect("src.fire", "a.value");
  ASSERT_TRUE(signal_to_data);
  EXPECT_NE(signal_to_data->find("a signal links to a slot"), std::string::npos);
}

TEST_F(PortTest, SingleLinkInPortRefusesASecondLink) {
  ASSERT_EQ(g->connect("src.value", "a.value"), std::nullopt);
  auto err = g->connect("src.computed", "a.value");
  ASSERT_TRUE(err);
  EXPECT_NE(err->find("'a.value' takes a single link and already has one"), std::string::npos);
  EXPECT_EQ(&a->value.get(), &src->value_);  // the first link is untouched
}

TEST_F(PortTest, MultiInPortTakesManyLinks) {
  ASSERT_EQ(g->connect("src.value", "a.many"), std::nullopt);
  ASSERT_EQ(g->connect("src.computed", "a.many"), std::nullopt);
  ASSERT_EQ(a->many.size(), 2u);
  EXPECT_EQ(a->many.get(0) + a->many.get(1), 1.5 + 3.0);
}

TEST_F(PortTest, ReadingAnUnlinkedInPortFailsTheRunWithItsName) {
  try {
    (void)a->value.get();
    FAIL() << "expected a RunFailure";
  } catch (const RunFailure& f) {
    EXPECT_EQ(f.moduleId(), "a");
    EXPECT_STREQ(f.what(), "in-port 'a.value' is read but not linked");
  }
}

TEST_F(PortTest, DisconnectAndRemoveLeaveNoDanglingLinks) {
  ASSERT_EQ(g->connect("src.value", "a.value"), std::nullopt);
  ASSERT_EQ(g->connect("src.fire", "b.take"), std::nullopt);
  EXPECT_TRUE(g->disconnect("src.value", "a.value"));
  EXPECT_FALSE(a->value.linked());
  EXPECT_FALSE(g->disconnect("src.value", "a.value"));
  g->remove("b");
  EXPECT_EQ(g->find("b"), nullptr);
  EXPECT_TRUE(g->links().empty());
  src->fire.emit(1.0);  // no slot left to call
}

TEST_F(PortTest, CheckLinkWorksOnRegistrySpecsAlone) {
  // The canvas asks the same function with the registry's port specs, before any module exists.
  const NodeType* s = reg.find("TestSource");
  const NodeType* k = reg.find("TestSink");
  LinkEnd from{"x.value", s->port("value"), 0};
  LinkEnd to{"y.count", k->port("count"), 0};
  ASSERT_TRUE(checkLink(from, to));
  LinkEnd ok_to{"y.value", k->port("value"), 0};
  EXPECT_EQ(checkLink(from, ok_to), std::nullopt);
  ok_to.existing_links = 1;
  EXPECT_TRUE(checkLink(from, ok_to));
}

TEST(Registry, ListsEveryShippedTypeWithPortsAndParams) {
  const Json j = test::registry().toJson();
  std::set<std::string> names;
  for (const auto& n : j["nodes"]) {
    names.insert(n["type"]);
    EXPECT_FALSE(n["help"].get<std::string>().empty()) << n["type"];
    EXPECT_FALSE(n["category"].get<std::string>().empty()) << n["type"];
    for (const auto& p : n["ports"]) EXPECT_FALSE(p["help"].get<std::string>().empty());
    for (const auto& p : n["params"]) EXPECT_FALSE(p["help"].get<std::string>().empty());
  }
  for (const char* t : {"EpisodeLoop", "Counter", "Repeater", "MTest", "TabularQ", "ChainWalk"})
    EXPECT_TRUE(names.count(t)) << t;
  const NodeType* q = test::registry().find("TabularQ");
  ASSERT_NE(q, nullptr);
  const ParamSpec* alpha = q->param("alpha");
  ASSERT_NE(alpha, nullptr);
  EXPECT_EQ(alpha->type->name, "real");
  EXPECT_EQ(alpha->default_value, Json(0.1));
  EXPECT_EQ(*alpha->limits.min, 0.0);
  EXPECT_EQ(*alpha->limits.max, 1.0);
  EXPECT_TRUE(q->param("states")->limits.required);
  EXPECT_EQ(q->port("action")->type->name, "action");
}

TEST(Param, SetChecksTypeAndRangeAndKeepsTheOldValueOnError) {
  auto m = test::registry().create("TabularQ");
  ParamBase* alpha = m->param("alpha");
  EXPECT_EQ(alpha->set(Json(0.5)), std::nullopt);
  EXPECT_EQ(alpha->value(), Json(0.5));
  EXPECT_EQ(*alpha->set(Json(1.5)), "1.5 is out of range: must be in [0, 1]");
  EXPECT_EQ(*alpha->set(Json("fast")), "expected a real number, got the string \"fast\"");
  EXPECT_EQ(alpha->value(), Json(0.5));
  ParamBase* states = m->param("states");
  EXPECT_EQ(*states->set(Json(2.5)), "expected an integer, got the number 2.5");
  EXPECT_EQ(states->set(Json(4.0)), std::nullopt);  // 4.0 is a whole number
  EXPECT_EQ(states->value(), Json(4));
}

}  // namespace
}  // namespace skygraph
