// Resume equals the uninterrupted run for the learners' states the chain walk's resume tests do
// not reach: Maze2D with DCOB (QLambda's episode count sets its alpha and tau; LinearQ's theta;
// NGnet's BFs), with WF-DCOB (wire-fitting's theta holds the wires' U_i), and a Q-table whose
// epsilon decays per episode (the tutorial's does not decay, so its episode count goes unseen).
#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/run_helpers.h"

namespace skygraph {
namespace {

void expectResumeEqualsWhole(const std::filesystem::path& graph, const std::string& name) {
  RunOptions o;
  o.graph_file = graph;
  o.seed = 3;
  const auto w = test::runWholeAndResumed(o, 8, 5, name);
  ASSERT_EQ(w.error, "");
  const std::string whole = test::csvWithoutWallTime(w.whole);
  EXPECT_EQ(std::count(whole.begin(), whole.end(), '\n'), 9);
  EXPECT_EQ(whole, test::csvWithoutWallTime(w.parts));
}

TEST(ResumeOfEachLearner, DcobResumedEqualsUninterrupted) {
  expectResumeEqualsWhole(test::sourceDir() / "graphs/maze2d/dcob.json", "resume-maze-dcob");
}

TEST(ResumeOfEachLearner, WfDcobResumedEqualsUninterrupted) {
  expectResumeEqualsWhole(test::sourceDir() / "graphs/maze2d/wf_dcob.json", "resume-maze-wfdcob");
}

TEST(ResumeOfEachLearner, AQTableWithDecayingEpsilonResumedEqualsUninterrupted) {
  Json g = Json::parse(test::readText(test::kChain));
  for (Json& n : g["nodes"])
    if (n["id"] == "learner") n["params"]["epsilon_decay"] = 0.2;
  const auto dir = test::freshDir("resume-chain-decay");
  std::ofstream(dir / "chain.json") << g.dump(1);
  expectResumeEqualsWhole(dir / "chain.json", "resume-chain-decay");
}

}  // namespace
}  // namespace skygraph
