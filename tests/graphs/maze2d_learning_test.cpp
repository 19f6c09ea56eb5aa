// Learning happens in the shipped Maze2D graphs (thesis section 4.5.1): fixed seeds 1-4, 300
// episodes of layout 0 with the 12 s limit. Measured when these bounds were set (mean over the
// four seeds): DCOB -0.491 over episodes 0-49 and 0.960 over 250-299; WF-DCOB -0.483 and 0.957;
// R16 -0.509 and -0.364; WF16 -0.509 and -0.333.
#include <gtest/gtest.h>

#include "engine/file/graph_file.h"
#include "engine/run/episode_loop.h"
#include "tests/support/test_registry.h"

namespace skygraph {
namespace {

struct Curve {
  double early = 0;  // mean return over episodes 0-49
  double late = 0;   // over 250-299
};

Curve learn(const std::string& graph) {
  Curve c;
  const int seeds = 4;
  for (int s = 1; s <= seeds; ++s) {
    LoadOptions o;
    o.seed = static_cast<std::uint64_t>(s);
    LoadResult r = loadGraphFile(test::sourceDir() / "graphs/maze2d" / graph, test::registry(), o);
    EXPECT_TRUE(r.ok()) << formatProblems(r.problems);
    if (!r.ok()) return c;
    r.graph->resetAll();
    auto* loop = static_cast<EpisodeLoop*>(r.graph->find("loop"));
    for (long e = 0; e < 300; ++e) {
      const double ret = loop->runEpisode(e).total_return;
      if (e < 50) c.early += ret / (50.0 * seeds);
      if (e >= 250) c.late += ret / (50.0 * seeds);
    }
  }
  return c;
}

TEST(Maze2DLearning, DcobReachesTheGoalWithin300Episodes) {
  const Curve c = learn("dcob.json");
  EXPECT_LT(c.early, -0.3);
  EXPECT_GT(c.late, 0.85);
}

TEST(Maze2DLearning, WfDcobReachesTheGoalWithin300Episodes) {
  const Curve c = learn("wf_dcob.json");
  EXPECT_LT(c.early, -0.3);
  EXPECT_GT(c.late, 0.85);
}

TEST(Maze2DLearning, RadialActionsLearnFarSlowerThanDcob) {
  // The thesis's ordering (figure 4.4): DCOB well ahead of R16 and WF16 at 300 episodes.
  const Curve r = learn("radial.json");
  const Curve w = learn("wf_radial.json");
  EXPECT_LT(r.late, 0.2);
  EXPECT_LT(w.late, 0.2);
}

}  // namespace
}  // namespace skygraph
