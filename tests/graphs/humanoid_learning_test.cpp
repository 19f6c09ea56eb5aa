// Learning happens in a shipped HumanoidML-crawling graph: the robot, which falls at first,
// learns to crawl. 3-DoF-Grid DCOB runs with the schedule of chapter 6's behavior modules
// (section 6.6.2: tau = 2 exp(-0.02 N_eps), alpha = max(0.05, 0.3 exp(-0.002 N_eps))), under
// which the crawl is acquired in about 120 episodes; with section 4.5.2's (tau0 = 5) it takes
// about 550, too long for CI. Measured on the model as SkyAI simulated it (capsules tip to tip,
// ODE's exact stepper, the representative joint of each coupled group) with
//   skygraph-run run graphs/humanoid/crawl/3dof_grid_dcob_ch6.json --episodes 118 --seed 1
// seed 1: mean return -38.99 over episodes 0-49 and 415.5 over 110-117; with quickstep, as this
// test runs, -38.15 and 281.0 (with quickstep and the groups' mean as the state: -40.13 and
// 223.2). Before the capsules were shortened, quickstep and the mean gave -38.0 and 352.
// A learner that does not learn stays near the -40 cut-off, so the bound on the late episodes
// cannot be met by chance.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "engine/file/graph_file.h"
#include "engine/run/episode_loop.h"
#include "tests/support/test_registry.h"

namespace skygraph {
namespace {

TEST(HumanoidLearning, ThreeDofGridDcobLearnsToCrawlWithTheChapter6Schedule) {
  LoadOptions o;
  o.seed = 1;
  LoadResult r = loadGraphFile(test::sourceDir() / "graphs/humanoid/crawl/3dof_grid_dcob_ch6.json",
                               test::registry(), o);
  ASSERT_TRUE(r.ok()) << formatProblems(r.problems);
  // On ODE's quick stepper: the exact one (the default) learns further but takes this test from
  // about 130 s to 300 s, the longest path of the whole suite.
  ASSERT_EQ(r.graph->find("robot")->param("stepper")->set(Json("quick")), std::nullopt);
  r.graph->resetAll();
  auto* loop = static_cast<EpisodeLoop*>(r.graph->find("loop"));
  double early = 0, late = 0;  // mean returns over episodes 0-49 and 110-117
  for (long e = 0; e < 118; ++e) {
    const double ret = loop->runEpisode(e).total_return;
    if (e < 50) early += ret / 50;
    if (e >= 110) late += ret / 8;
  }
  std::printf("seed 1: mean return %.3f over episodes 0-49, %.3f over 110-117\n", early, late);
  // At first nearly every episode ends at the -40 cut-off after the robot falls.
  EXPECT_LT(early, -35.0);
  // Then it crawls for the whole 20 s (measured with quickstep: 281.0 at episodes 110-117).
  EXPECT_GT(late, 250.0);
}

}  // namespace
}  // namespace skygraph
