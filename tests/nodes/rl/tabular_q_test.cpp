#include "nodes/rl/tabular_q.h"

#include <gtest/gtest.h>

#include "engine/core/run_failure.h"
#include "engine/file/graph_file.h"
#include "engine/run/episode_loop.h"
#include "tests/support/run_helpers.h"

namespace skygraph {
namespace {

// A 3-state chain with no slip: from the middle, one move ends the episode either way.
const char* kTinyChain = R"({"skygraph": 1, "nodes": [
    {"id": "loop", "type": "EpisodeLoop", "params": {"max_steps": 10}},
    {"id": "walk", "type": "ChainWalk", "params": {"length": 3, "slip": 0}},
    {"id": "q", "type": "TabularQ",
     "params": {"states": 3, "alpha": 0.5, "gamma": 0.9, "epsilon": 0}}],
  "links": [
    {"from": "loop.episode_start", "to": "walk.episode_start"},
    {"from": "loop.control_step", "to": "q.step"},
    {"from": "walk.state", "to": "q.state"},
    {"from": "q.action", "to": "walk.act"},
    {"from": "walk.reward", "to": "q.reward"},
    {"from": "walk.reward", "to": "loop.reward"},
    {"from": "walk.end", "to": "loop.end_episode"},
    {"from": "loop.episode_end", "to": "q.episode_end"}]})";

TEST(TabularQ, TerminalUpdateByHand) {
  LoadResult r = loadGraphText(kTinyChain, "tiny.json", ".", test::registry());
  ASSERT_TRUE(r.ok()) << formatProblems(r.problems);
  for (const auto& m : r.graph->modules()) m->reset();
  auto* loop = static_cast<EpisodeLoop*>(r.graph->find("loop"));
  auto* q = static_cast<TabularQ*>(r.graph->find("q"));
  const EpisodeResult first = loop->runEpisode(0);
  ASSERT_EQ(first.steps, 1);
  // Q(1, a) += alpha (r - Q(1, a)) with next value 0 at the terminal: 0.5 * r.
  const Eigen::MatrixXd& table = q->q.get();
  const bool went_right = first.total_return > 0;
  const int a = went_right ? 1 : 0;
  EXPECT_DOUBLE_EQ(first.total_return, went_right ? 0.99 : -1.01);
  EXPECT_DOUBLE_EQ(table(1, a), 0.5 * first.total_return);
  EXPECT_DOUBLE_EQ(table(1, 1 - a), 0.0);
  // Greedy from now on: after a bad first move the untried action (value 0) wins, then sticks.
  loop->runEpisode(1);
  loop->runEpisode(2);
  EXPECT_DOUBLE_EQ(table(1, 1), went_right ? 0.99 * (1 - 0.125) : 0.99 * 0.75);
  EXPECT_GT(table(1, 1), table(1, 0));
}

TEST(TabularQ, StateOutsideTheTableFailsTheRunNamingTheModule) {
  std::string text = kTinyChain;
  text.replace(text.find("\"length\": 3"), 11, "\"length\": 9");
  LoadResult r = loadGraphText(text, "tiny.json", ".", test::registry());
  ASSERT_TRUE(r.ok()) << formatProblems(r.problems);
  for (const auto& m : r.graph->modules()) m->reset();
  try {
    static_cast<EpisodeLoop*>(r.graph->find("loop"))->runEpisode(0);
    FAIL() << "expected a RunFailure";
  } catch (const RunFailure& f) {
    EXPECT_EQ(f.moduleId(), "q");
    EXPECT_STREQ(f.what(), "state 4 is outside 0..2");
  }
}

// Learning happened: measured over seeds 1-5 with the shipped tutorial graph, the mean return
// was 0.44 over episodes 0-9 and 0.929 over episodes 150-199 (the best possible is 0.95).
TEST(TabularQ, TutorialGraphLearnsToWalkRight) {
  double early = 0, late = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto dir = test::freshDir("tabular-q-learns-" + std::to_string(seed));
    RunOptions o;
    o.graph_file = test::sourceDir() / "graphs/tutorial/chain_walk.json";
    o.out_dir = dir;
    o.seed = seed;
    auto run = test::runGraph(o);
    ASSERT_EQ(run.code, kExitOk) << run.err;
    const auto ret = episodeReturns(dir);
    ASSERT_EQ(ret.size(), 200u);
    early += test::mean(ret, 0, 10) / 5;
    late += test::mean(ret, 150, 200) / 5;
  }
  EXPECT_LT(early, 0.6);
  EXPECT_GT(late, 0.9);
}

}  // namespace
}  // namespace skygraph
