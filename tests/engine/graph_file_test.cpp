// What the graph file format can express: composites (inline and from libraries, instantiated
// many times), graph parameters, --set, and the frozen copy a run keeps.
#include <gtest/gtest.h>

#include "engine/file/graph_file.h"
#include "tests/support/test_registry.h"

namespace skygraph {
namespace {

std::filesystem::path testGraph(const std::string& name) {
  return test::sourceDir() / "tests/engine/graphs" / name;
}

double paramValue(const Graph& g, const std::string& node, const std::string& param) {
  return g.find(node)->param(param)->value().get<double>();
}

TEST(GraphFile, CompositesFlattenIntoPrefixedModules) {
  LoadResult r = loadGraphFile(testGraph("composites.json"), test::registry());
  ASSERT_TRUE(r.ok()) << formatProblems(r.problems);
  const Graph& g = *r.graph;
  for (const char* id : {"loop", "w1/env", "w2/env", "a1/q", "a1/steps", "a2/q", "a2/steps"})
    EXPECT_NE(g.find(id), nullptr) << id;
  EXPECT_EQ(g.modules().size(), 7u);
  // Links through exported ports reach the inner modules.
  EXPECT_TRUE(g.findPort("a1/q.state")->peers().front() == g.findPort("w1/env.state"));
  // Inner links of each instance stay inside it.
  EXPECT_EQ(g.findPort("a2/q.action")->peers().size(), 2u);  // a2/steps.tick and w2/env.act
}

TEST(GraphFile, ParametersFlowFromGraphToCompositeToNode) {
  LoadResult r = loadGraphFile(testGraph("composites.json"), test::registry());
  ASSERT_TRUE(r.ok()) << formatProblems(r.problems);
  EXPECT_EQ(paramValue(*r.graph, "a1/q", "alpha"), 0.25);  // $lr
  EXPECT_EQ(paramValue(*r.graph, "a2/q", "alpha"), 0.3);   // the composite's default
  EXPECT_EQ(paramValue(*r.graph, "w1/env", "slip"), 0.1);  // $slip, object form
  EXPECT_EQ(paramValue(*r.graph, "w2/env", "slip"), 0.0);
}

TEST(GraphFile, SetOverridesGraphParametersAndIsFrozen) {
  LoadOptions o;
  o.sets = {{"lr", "0.5"}, {"slip", "0.2"}};
  LoadResult r = loadGraphFile(testGraph("composites.json"), test::registry(), o);
  ASSERT_TRUE(r.ok()) << formatProblems(r.problems);
  EXPECT_EQ(paramValue(*r.graph, "a1/q", "alpha"), 0.5);
  EXPECT_EQ(paramValue(*r.graph, "w1/env", "slip"), 0.2);
  EXPECT_EQ(r.frozen["params"]["lr"], Json(0.5));
  EXPECT_EQ(r.frozen["params"]["slip"]["value"], Json(0.2));
  EXPECT_EQ(r.frozen["params"]["slip"]["help"], "Slip probability.");
  // The library composite is copied in, so the frozen graph needs no other file.
  ASSERT_TRUE(r.frozen["composites"]["QAgent"].is_object());
  LoadResult again = loadGraphText(r.frozen.dump(), "frozen", "/nonexistent", test::registry());
  ASSERT_TRUE(again.ok()) << formatProblems(again.problems);
  EXPECT_EQ(paramValue(*again.graph, "a1/q", "alpha"), 0.5);
}

TEST(GraphFile, SetOfAnUnknownParameterIsAProblem) {
  LoadOptions o;
  o.sets = {{"learning_rate", "0.5"}};
  LoadResult r = loadGraphFile(testGraph("composites.json"), test::registry(), o);
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems[0].format(),
            "<graph>: --set learning_rate: the graph has no parameter 'learning_rate' (its "
            "parameters: lr, slip)");
}

TEST(GraphFile, SetValueThatBreaksARangeIsReportedAtTheNodeThatUsesIt) {
  LoadOptions o;
  o.sets = {{"lr", "7"}};
  LoadResult r = loadGraphFile(testGraph("composites.json"), test::registry(), o);
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_NE(r.problems[0].message.find("node 'a1/q' (TabularQ): parameter 'alpha': 7 is out of "
                                       "range: must be in [0, 1] (value of $alpha)"),
            std::string::npos)
      << r.problems[0].format();
}

TEST(GraphFile, UiSectionIsIgnoredAndKeptInTheFrozenCopy) {
  const std::string text = R"({"skygraph": 1, "ui": {"zoom": 2, "nodes": {"loop": {"x": 1}}},
    "nodes": [{"id": "loop", "type": "EpisodeLoop"}]})";
  LoadResult r = loadGraphText(text, "ui.json", ".", test::registry());
  ASSERT_TRUE(r.ok()) << formatProblems(r.problems);
  EXPECT_EQ(r.frozen["ui"]["zoom"], 2);
}

TEST(GraphFile, ByteOrderMarkIsSkipped) {
  // Some editors start UTF-8 files with one; positions still count from the first real byte.
  LoadResult r = loadGraphFile(testGraph("bom.json"), test::registry());
  EXPECT_TRUE(r.ok()) << formatProblems(r.problems);
}

TEST(GraphFile, RunSectionGivesDefaults) {
  const std::string text = R"({"skygraph": 1, "run": {"episodes": 250, "seed": 9},
    "nodes": [{"id": "loop", "type": "EpisodeLoop"}]})";
  LoadResult r = loadGraphText(text, "t.json", ".", test::registry());
  ASSERT_TRUE(r.ok()) << formatProblems(r.problems);
  EXPECT_EQ(r.default_episodes, 250);
  EXPECT_EQ(r.default_seed, 9u);
}

// A composite no node uses is checked all the same, where it is written; one that is fine adds
// no module to the graph.
TEST(GraphFile, UnusedCompositesAreCheckedToo) {
  const std::string text = R"({"skygraph": 1, "composites": {
    "Broken": {"nodes": [{"id": "a", "type": "NoSuchType"}], "links": []},
    "Fine": {"nodes": [{"id": "c", "type": "Counter"}], "links": []}},
  "nodes": [{"id": "loop", "type": "EpisodeLoop"}]})";
  LoadResult r = loadGraphText(text, "t.json", ".", test::registry());
  ASSERT_EQ(r.problems.size(), 1u) << formatProblems(r.problems);
  EXPECT_EQ(r.problems[0].format(), "t.json:2:46: node 'Broken/a': unknown node type 'NoSuchType'");

  const std::string fine = R"({"skygraph": 1, "composites": {
    "Fine": {"nodes": [{"id": "c", "type": "Counter"}], "links": []}},
  "nodes": [{"id": "loop", "type": "EpisodeLoop"}]})";
  LoadResult ok = loadGraphText(fine, "t.json", ".", test::registry());
  ASSERT_TRUE(ok.ok()) << formatProblems(ok.problems);
  EXPECT_EQ(ok.graph->modules().size(), 1u);
}

TEST(GraphFile, MigrationRefusesVersionsItDoesNotKnow) {
  Json doc = {{"skygraph", 1}};
  std::string why;
  EXPECT_TRUE(migrateGraphDocument(doc, 1, why));
  EXPECT_FALSE(migrateGraphDocument(doc, 2, why));
  EXPECT_EQ(why, "unknown format version 2 (this build reads versions 1 to 1)");
}

}  // namespace
}  // namespace skygraph
