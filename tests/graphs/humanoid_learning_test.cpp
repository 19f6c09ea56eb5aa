// Learning happens in the shipped HumanoidML-crawling graphs (thesis section 4.5.2): fixed seeds,
// the thesis's settings, only fewer episodes than its curves. Bounds come from the runs of
// `tests/bench/humanoid_curves.sh build 200 3dof_grid`, which writes every return to
// build/humanoid_curves/; measured when these bounds were set:
// 3-DoF-Grid DCOB, seeds 1-5, episodes 0-49 against 100-149: -39.78 -> -37.35, -41.90 -> -36.36,
// -39.71 -> -39.08, -36.91 -> -36.54, -41.92 -> -40.04 (mean -40.04 -> -37.88); episodes that
// crawl to a positive return, 6 -> 11 of 250. Every seed rises, but slowly: the thesis's curves
// run a thousand episodes and more, and one episode's return scatters by 14 around the mean, so
// the bound below is the mean rise over all five seeds, not any seed's.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "engine/file/graph_file.h"
#include "engine/run/episode_loop.h"
#include "tests/support/test_registry.h"

namespace skygraph {
namespace {

struct Windows {
  double early = 0;  // mean return over episodes 0-49
  double late = 0;   // over the last 50 episodes
};

Windows crawl(const std::string& graph, std::uint64_t seed, long episodes) {
  Windows w;
  LoadOptions o;
  o.seed = seed;
  LoadResult r = loadGraphFile(test::sourceDir() / "graphs/humanoid/crawl" / graph,
                               test::registry(), o);
  EXPECT_TRUE(r.ok()) << formatProblems(r.problems);
  if (!r.ok()) return w;
  r.graph->resetAll();
  auto* loop = static_cast<EpisodeLoop*>(r.graph->find("loop"));
  for (long e = 0; e < episodes; ++e) {
    const double ret = loop->runEpisode(e).total_return;
    if (e < 50) w.early += ret / 50.0;
    if (e >= episodes - 50) w.late += ret / 50.0;
  }
  std::printf("%s seed %llu: mean return %.3f over episodes 0-49, %.3f over %ld-%ld\n",
              graph.c_str(), static_cast<unsigned long long>(seed), w.early, w.late,
              episodes - 50, episodes - 1);
  return w;
}

TEST(HumanoidLearning, ThreeDofGridDcobReturnRisesOverTheFirst150Episodes) {
  double early = 0, late = 0;
  const int seeds = 5;
  for (std::uint64_t s = 1; s <= seeds; ++s) {
    const Windows w = crawl("3dof_grid_dcob.json", s, 150);
    early += w.early / seeds;
    late += w.late / seeds;
  }
  std::printf("mean over seeds 1-%d: %.3f -> %.3f\n", seeds, early, late);
  // At first nearly every episode ends at the -40 cut-off after the robot falls.
  EXPECT_LT(early, -39.0);
  EXPECT_GT(late - early, 1.0);
}

}  // namespace
}  // namespace skygraph
