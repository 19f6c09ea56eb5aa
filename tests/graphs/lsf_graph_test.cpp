// LS fusion running the humanoid: behaviors built in the running graph, one linked at a time,
// transfers taking their source's policy, and a resumed run equal to an uninterrupted one.
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "engine/core/json_value.h"
#include "engine/file/graph_file.h"
#include "tests/support/run_helpers.h"

namespace skygraph {
namespace {

// The shipped LSF graph cut to the 3-DoF and 16-DoF spaces (the spring-damper templates of 6-
// and 7-DoF take seconds to allocate), with short episodes and LS parameters that make the
// strategies act within a few episodes: selection every 2 episodes, greedy (tau_lsd 0), quick
// statistics (alpha_R 0.5), and a source "trained enough" as soon as its deviation is below its
// maximum (sigma_th 1).
std::filesystem::path smallLsfGraph(const std::string& name, double sigma_th = 1.0) {
  std::ifstream in(test::sourceDir() / "graphs/humanoid/crawl_ch6/lsf.json");
  Json g = Json::parse(in);
  auto keep = [](const std::string& id) {
    return id.rfind("s", 0) != 0 || id.rfind("s3_", 0) == 0 || id.rfind("s16_", 0) == 0;
  };
  Json nodes = Json::array();
  for (auto& n : g["nodes"])
    if (keep(n["id"])) nodes.push_back(n);
  for (auto& n : nodes)
    if (n["id"] == "lsf") {
      n["params"]["spaces"] = "s3,s16";
      n["params"]["n_lsbh"] = 2;
      n["params"]["tau_lsd0"] = 0.0;
      n["params"]["sigma_th"] = sigma_th;
      n["params"]["alpha_R"] = 0.5;
    }
  g["nodes"] = nodes;
  Json links = Json::array();
  for (auto& l : g["links"]) {
    const std::string f = l["from"], t = l["to"];
    if (keep(f.substr(0, f.find('.'))) && keep(t.substr(0, t.find('.')))) links.push_back(l);
  }
  g["links"] = links;
  g["params"]["max_time"]["value"] = 1.0;
  g.erase("ui");
  const auto dir = test::freshDir(name);
  const auto path = dir / "lsf_small.json";
  std::ofstream(path) << g.dump(2);
  return path;
}

std::vector<Json> eventsOf(const std::filesystem::path& run, const std::string& type) {
  std::vector<Json> out;
  std::ifstream in(run / "events.jsonl");
  std::string line;
  while (std::getline(in, line)) {
    Json e = Json::parse(line);
    if (e.value("type", "") == type) out.push_back(e);
  }
  return out;
}

TEST(LsfGraph, BehaviorsAreBuiltInTheRunningGraphAndTransfersFollowTheirSources) {
  RunOptions o;
  o.graph_file = smallLsfGraph("lsf-build");
  o.out_dir = test::freshDir("lsf-build-run");
  o.episodes = 12;
  o.seed = 3;
  const auto r = test::runGraph(o);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const auto sel = eventsOf(o.out_dir, "ls_selection");
  // Episodes 0, 2, ..., 10.
  ASSERT_EQ(sel.size(), 6u);
  EXPECT_EQ(sel[0]["behavior"], "B0");
  EXPECT_EQ(sel[0]["lineage"], "S(3)");  // X_16 has no default BFs: the only proposal
  EXPECT_TRUE(sel[0]["generated"].get<bool>());
  std::set<std::string> strategies;
  for (const auto& e : sel) strategies.insert(e["strategy"].get<std::string>());
  EXPECT_TRUE(strategies.count("accelerating") || strategies.count("freeing"))
      << "no transfer in 12 episodes";
  // Every built module was added through the engine's structure changes, and one behavior at a
  // time was linked to the robot.
  const auto adds = eventsOf(o.out_dir, "add_module");
  int built = 0;
  for (const auto& e : sel) built += e["generated"].get<bool>();
  EXPECT_EQ(static_cast<int>(adds.size()), 4 * built);
  for (const auto& e : adds) EXPECT_FALSE(e.contains("refused")) << e.dump();
  for (const auto& e : eventsOf(o.out_dir, "connect"))
    EXPECT_FALSE(e.contains("refused")) << e.dump();
  for (const auto& e : eventsOf(o.out_dir, "disconnect"))
    EXPECT_FALSE(e.contains("refused")) << e.dump();
  // A transfer's BFs are in the run directory: the source's 125 over the 3-DoF angles
  // (accelerating), or mapped onto the 16-DoF angles (freeing).
  for (const auto& e : sel)
    if (e["strategy"] == "accelerating") {
      const auto file = o.out_dir / ("lsf/" + e["behavior"].get<std::string>() + "_bfs.json");
      ASSERT_TRUE(std::filesystem::exists(file)) << file;
      Json bfs = Json::parse(test::readText(file));
      EXPECT_EQ(bfs["dimension"], 3);
      EXPECT_EQ(bfs["bfs"].size(), 125u);
    }
  for (const auto& e : sel)
    if (e["strategy"] == "freeing") {
      const auto file = o.out_dir / ("lsf/" + e["behavior"].get<std::string>() + "_bfs.json");
      ASSERT_TRUE(std::filesystem::exists(file)) << file;
      Json bfs = Json::parse(test::readText(file));
      EXPECT_EQ(bfs["dimension"], 16);
      EXPECT_EQ(bfs["bfs"].size(), 125u);
    }
}

// A graph saved from the workbench after a run holds that run's generated modules; a new run of
// it starts from no behavior and builds its own, under the same ids, without a refused change.
TEST(LsfGraph, AGraphSavedWithGeneratedModulesRunsAfresh) {
  const auto file = smallLsfGraph("lsf-stale");
  Json g = Json::parse(test::readText(file));
  for (const auto& n : Json(g["nodes"]))
    if (n["id"] == "s3_bf") {
      Json stale = n;
      stale["id"] = "lsf_B0_bf";
      g["nodes"].push_back(stale);
    }
  g["links"].push_back({{"from", "s3_dof.joint_angles"}, {"to", "lsf_B0_bf.state"}});
  std::ofstream(file) << g.dump(2);
  RunOptions o;
  o.graph_file = file;
  o.out_dir = test::freshDir("lsf-stale-run");
  o.episodes = 2;
  const auto r = test::runGraph(o);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  for (const auto& e : eventsOf(o.out_dir, "add_module"))
    EXPECT_FALSE(e.contains("refused")) << e.dump();
  const auto sel = eventsOf(o.out_dir, "ls_selection");
  ASSERT_FALSE(sel.empty());
  EXPECT_EQ(sel[0]["behavior"], "B0");
}

// Bad LS fusion set-ups are refused at load naming the node and the parameter, or at the run's
// start naming the missing template; nothing runs.
TEST(LsfGraph, BadSetUpsAreRefusedNamingNodeAndParameter) {
  auto withParams = [](const std::string& name, const Json& params) {
    const auto file = smallLsfGraph(name);
    Json g = Json::parse(test::readText(file));
    for (auto& n : g["nodes"])
      if (n["id"] == "lsf")
        for (const auto& [k, v] : params.items()) n["params"][k] = v;
    std::ofstream(file) << g.dump(2);
    return file;
  };
  struct Case {
    Json params;
    std::string expected;
  };
  const Case load_cases[] = {
      {{{"spaces", ""}}, "node 'lsf' (LSFusion): parameter 'spaces': names no space pair"},
      {{{"strategies", "scratch,planning"}}, "parameter 'strategies': LS-planning needs"},
      {{{"strategies", "scratch,guessing"}}, "'guessing' is not scratch, accelerating or freeing"},
      {{{"f_accel", 1.0}}, "parameter 'f_accel': must be below 1"},
      {{{"max_behaviors", 21}}, "parameter 'max_behaviors'"},
      {{{"no_default_bfs", "s9"}}, "parameter 'no_default_bfs': 's9' is not one of `spaces`"},
  };
  int i = 0;
  for (const auto& c : load_cases) {
    const auto file = withParams("lsf-bad-" + std::to_string(i++), c.params);
    const LoadResult r = loadGraphFile(file, test::registry());
    EXPECT_FALSE(r.ok()) << c.expected;
    EXPECT_NE(formatProblems(r.problems).find(c.expected), std::string::npos)
        << formatProblems(r.problems);
  }
  // A space without its template: the run stops before its first episode, naming it.
  RunOptions o;
  o.graph_file = withParams("lsf-bad-space", {{"spaces", "s3,s5"}, {"no_default_bfs", ""}});
  o.out_dir = test::freshDir("lsf-bad-space-run");
  o.episodes = 1;
  const auto r = test::runGraph(o);
  EXPECT_NE(r.code, kExitOk);
  EXPECT_NE(r.err.find("space 's5' has no template node 's5_bf'"), std::string::npos) << r.err;
}

TEST(LsfGraph, AResumedRunEqualsAnUninterruptedOne) {
  RunOptions o;
  o.graph_file = smallLsfGraph("lsf-resume");
  o.seed = 5;
  o.checkpoint_every = 1;
  const auto w = test::runWholeAndResumed(o, 10, 5, "lsf-resume");
  ASSERT_TRUE(w.error.empty()) << w.error;
  EXPECT_EQ(test::csvWithoutWallTime(w.whole), test::csvWithoutWallTime(w.parts));
  const auto a = eventsOf(w.whole, "ls_selection");
  const auto b = eventsOf(w.parts, "ls_selection");
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i]["behavior"], b[i]["behavior"]);
    EXPECT_EQ(a[i]["lineage"], b[i]["lineage"]);
  }
}

}  // namespace
}  // namespace skygraph
