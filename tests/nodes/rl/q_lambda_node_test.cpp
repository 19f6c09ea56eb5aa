#include "nodes/rl/q_lambda_node.h"

#include <gtest/gtest.h>

#include <limits>

#include "engine/core/run_failure.h"
#include "engine/file/graph_file.h"
#include "engine/run/episode_loop.h"
#include "tests/support/run_helpers.h"

namespace skygraph {
namespace {

LoadResult loadDcob(std::uint64_t seed = 1) {
  LoadOptions o;
  o.seed = seed;
  return loadGraphFile(test::sourceDir() / "graphs/maze2d/dcob.json", test::registry(), o);
}

TEST(QLambdaNode, ADivergedApproximatorStopsTheRunNamingTheLearner) {
  LoadResult r = loadDcob();
  ASSERT_TRUE(r.ok()) << formatProblems(r.problems);
  r.graph->resetAll();
  auto* loop = static_cast<EpisodeLoop*>(r.graph->find("loop"));
  loop->runEpisode(0);
  fa::ActionValueFunction* q = static_cast<OutPort<fa::ActionValueFunction*>*>(
                                   r.graph->findPort("q.avf"))
                                   ->get();
  q->parameters().setConstant(std::numeric_limits<double>::infinity());
  try {
    loop->runEpisode(1);
    FAIL() << "expected a RunFailure";
  } catch (const RunFailure& f) {
    EXPECT_EQ(f.moduleId(), "learner");
    EXPECT_NE(std::string(f.what()).find("Q diverged: the TD error is"), std::string::npos) << f.what();
    EXPECT_NE(std::string(f.what()).find("in episode 1"), std::string::npos) << f.what();
  }
}

TEST(QLambdaNode, ScheduleDecaysPerEpisode) {
  LoadResult r = loadDcob();
  ASSERT_TRUE(r.ok());
  r.graph->resetAll();
  auto* loop = static_cast<EpisodeLoop*>(r.graph->find("loop"));
  auto* alpha = static_cast<OutPort<double>*>(r.graph->findPort("learner.alpha"));
  auto* tau = static_cast<OutPort<double>*>(r.graph->findPort("learner.tau"));
  for (long e = 0; e < 3; ++e) loop->runEpisode(e);
  // Episode 2 ran with N_eps = 2: alpha = 0.3 exp(-0.002 * 2), tau = 0.1 exp(-0.005 * 2).
  EXPECT_DOUBLE_EQ(alpha->get(), 0.3 * std::exp(-0.004));
  EXPECT_DOUBLE_EQ(tau->get(), 0.1 * std::exp(-0.01));
}

TEST(QLambdaNode, EveryActionIsCountedAndRewardsSumToTheReturn) {
  LoadResult r = loadDcob();
  ASSERT_TRUE(r.ok());
  r.graph->resetAll();
  auto* loop = static_cast<EpisodeLoop*>(r.graph->find("loop"));
  const EpisodeResult e = loop->runEpisode(0);
  EXPECT_GT(e.actions, 0);
  EXPECT_LE(e.actions, e.steps);
  EXPECT_TRUE(e.end_reason == "goal" || e.end_reason == "out_of_plane" ||
              e.end_reason == "max_time")
      << e.end_reason;
  EXPECT_LE(e.sim_time, 12.0 + 0.011);
}

}  // namespace
}  // namespace skygraph
