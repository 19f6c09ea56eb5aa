#include "engine/core/graph.h"

#include <gtest/gtest.h>

#include "tests/support/test_registry.h"

namespace skygraph {
namespace {

// Notes the order of resets in a shared log.
class Stage final : public Module {
 public:
  static NodeInfo info() { return {"TestStage", "test", "Logs its reset."}; }
  InPort<double> in{this, "in", "Upstream value.", {.required = false}};
  OutPort<double> out{this, "out", &value_, "Downstream value."};
  static inline std::vector<std::string>* log = nullptr;
  void reset() override { log->push_back(id()); }

 private:
  double value_ = 0;
};

TEST(Graph, ResetAllResetsSourcesBeforeTheModulesThatReadThem) {
  NodeRegistry reg;
  reg.add<Stage>();
  Graph g(reg, 1);
  std::vector<std::string> log;
  Stage::log = &log;
  for (const char* id : {"c", "a", "b", "lone"}) g.add(reg.create("TestStage"), id);
  ASSERT_EQ(g.connect("a.out", "b.in"), std::nullopt);
  ASSERT_EQ(g.connect("b.out", "c.in"), std::nullopt);
  g.resetAll();
  EXPECT_EQ(log, (std::vector<std::string>{"a", "b", "c", "lone"}));
}

TEST(Graph, ResetAllSurvivesACycleOfPulls) {
  NodeRegistry reg;
  reg.add<Stage>();
  Graph g(reg, 1);
  std::vector<std::string> log;
  Stage::log = &log;
  g.add(reg.create("TestStage"), "a");
  g.add(reg.create("TestStage"), "b");
  ASSERT_EQ(g.connect("a.out", "b.in"), std::nullopt);
  ASSERT_EQ(g.connect("b.out", "a.in"), std::nullopt);
  g.resetAll();
  EXPECT_EQ(log.size(), 2u);
}

// A group of modules posted with its links (as LS fusion adds a behavior) is reset once the
// links exist, sources first; the modules already there are not reset again.
TEST(Graph, ModulesAddedInOneBatchAreResetAfterItsLinksSourcesFirst) {
  NodeRegistry reg;
  reg.add<Stage>();
  Graph g(reg, 1);
  std::vector<std::string> log;
  Stage::log = &log;
  g.add(reg.create("TestStage"), "old");
  g.post(AddModule{"B0/c", "TestStage", Json::object()});
  g.post(AddModule{"B0/a", "TestStage", Json::object()});
  g.post(AddModule{"B0/b", "TestStage", Json::object()});
  g.post(AddModule{"gone", "TestStage", Json::object()});
  g.post(Connect{"old.out", "B0/a.in"});
  g.post(Connect{"B0/a.out", "B0/b.in"});
  g.post(Connect{"B0/b.out", "B0/c.in"});
  g.post(RemoveModule{"gone"});
  g.applyPending();
  EXPECT_EQ(log, (std::vector<std::string>{"B0/a", "B0/b", "B0/c"}));
  // One change applied on its own (the canvas's) resets at once, as before.
  log.clear();
  ASSERT_EQ(g.apply(AddModule{"d", "TestStage", Json::object()}), std::nullopt);
  EXPECT_EQ(log, (std::vector<std::string>{"d"}));
}

TEST(Graph, OutputPathStaysInsideTheRunDirectory) {
  Graph g(test::registry(), 1);
  std::string why;
  EXPECT_FALSE(g.outputPath("bfs.json", why));
  EXPECT_EQ(why, "there is no run directory to write 'bfs.json' into");
  g.setRunDirectory("/runs/r1");
  EXPECT_EQ(*g.outputPath("bfs.json", why), "/runs/r1/bfs.json");
  EXPECT_EQ(*g.outputPath("sub/./x.csv", why), "/runs/r1/sub/x.csv");
  EXPECT_EQ(*g.outputPath("sub/../x.csv", why), "/runs/r1/x.csv");
  EXPECT_FALSE(g.outputPath("/etc/passwd", why));
  EXPECT_EQ(why, "'/etc/passwd' must be a relative path inside the run directory");
  EXPECT_FALSE(g.outputPath("../../home/x", why));
  EXPECT_EQ(why, "'../../home/x' leaves the run directory");
  EXPECT_FALSE(g.outputPath("a/../../x", why));
  EXPECT_FALSE(g.outputPath("", why));
}

TEST(Graph, OutputPathNeverTakesTheRunsOwnFiles) {
  Graph g(test::registry(), 1);
  g.setRunDirectory("/runs/r1");
  std::string why;
  for (const char* name :
       {"episodes.csv", "graph.json", "run.json", "events.jsonl", "run.lock", "checkpoints",
        "checkpoints/episode-00000003.json", "run.json.tmp", "x/../events.jsonl", ".", "sub/.."}) {
    EXPECT_FALSE(g.outputPath(name, why)) << name;
    EXPECT_NE(why.find("is a file or folder of the run itself"), std::string::npos) << why;
  }
  EXPECT_TRUE(g.outputPath("episodes.csv.bak", why));
  EXPECT_TRUE(g.outputPath("sub/episodes.csv", why));
}

TEST(Graph, NodeIdsAreCheckedCharacters) {
  EXPECT_TRUE(isValidNodeId("learner"));
  EXPECT_TRUE(isValidNodeId("agent/q_1-b"));
  EXPECT_FALSE(isValidNodeId(""));
  EXPECT_FALSE(isValidNodeId("a.b"));
  EXPECT_FALSE(isValidNodeId("a b"));
  EXPECT_FALSE(isValidNodeId("/a"));
  EXPECT_FALSE(isValidNodeId("a//b"));
  std::string node, port;
  EXPECT_TRUE(splitPortLabel("agent/q.state", node, port));
  EXPECT_EQ(node, "agent/q");
  EXPECT_EQ(port, "state");
  EXPECT_FALSE(splitPortLabel("nodot", node, port));
  EXPECT_FALSE(splitPortLabel(".x", node, port));
  EXPECT_FALSE(splitPortLabel("x.", node, port));
}

TEST(Graph, StructureRecordsParametersAndLinksForCheckpoints) {
  Graph g(test::registry(), 1);
  auto q = test::registry().create("TabularQ");
  ASSERT_EQ(q->param("states")->set(Json(3)), std::nullopt);
  g.add(std::move(q), "q");
  g.add(test::registry().create("ChainWalk"), "walk");
  ASSERT_EQ(g.connect("walk.state", "q.state"), std::nullopt);
  const Json s = g.structure();
  ASSERT_EQ(s["nodes"].size(), 2u);
  EXPECT_EQ(s["nodes"][0]["id"], "q");
  EXPECT_EQ(s["nodes"][0]["type"], "TabularQ");
  EXPECT_EQ(s["nodes"][0]["params"]["states"], 3);
  EXPECT_EQ(s["links"][0], Json({{"from", "walk.state"}, {"to", "q.state"}}));
}

}  // namespace
}  // namespace skygraph
