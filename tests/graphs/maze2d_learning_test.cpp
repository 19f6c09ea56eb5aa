// Learning happens in the shipped Maze2D graphs (thesis section 4.5.1): fixed seeds 1-4, 300
// episodes of layout 0 with the 12 s limit. Measured when these bounds were set (mean over the
// four seeds): DCOB -0.491 over episodes 0-49 and 0.960 over 250-299; WF-DCOB -0.483 and 0.957;
// R16 -0.509 and -0.364; WF16 -0.509 and -0.333. The tutorial (R4, 500 episodes): -0.523 over
// episodes 0-49 and 0.967 over 450-499.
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

// Mean returns over seeds 1-4 of episodes 0-49 and of the last 50 of `episodes`.
Curve learn(const std::string& graph, long episodes = 300) {
  Curve c;
  const int seeds = 4;
  for (int s = 1; s <= seeds; ++s) {
    LoadOptions o;
    o.seed = static_cast<std::uint64_t>(s);
    LoadResult r = loadGraphFile(test::sourceDir() / "graphs" / graph, test::registry(), o);
    EXPECT_TRUE(r.ok()) << formatProblems(r.problems);
    if (!r.ok()) return c;
    r.graph->resetAll();
    auto* loop = static_cast<EpisodeLoop*>(r.graph->find("loop"));
    for (long e = 0; e < episodes; ++e) {
      const double ret = loop->runEpisode(e).total_return;
      if (e < 50) c.early += ret / (50.0 * seeds);
      if (e >= episodes - 50) c.late += ret / (50.0 * seeds);
    }
  }
  return c;
}

TEST(Maze2DLearning, WfDcobReachesTheGoalWithin300Episodes) {
  const Curve c = learn("maze2d/wf_dcob.json");
  EXPECT_LT(c.early, -0.3);
  EXPECT_GT(c.late, 0.85);
}

// The thesis's ordering (figure 4.4) in one test: DCOB reaches the goal, and R16 and WF16 learn
// too, far slower. Their rise, late minus early, is what a non-learner does not show: measured
// (skygraph-run run graphs/maze2d/radial.json --episodes 300 --seed S [--set alpha0=0], S = 1-4)
// 0.145 for R16 and 0.176 for WF16 (per seed 0.100-0.180 and 0.120-0.221), and with alpha0 = 0,
// whose Boltzmann selection over Q = 0 stays uniform, -0.000 for both (per seed within 0.001).
TEST(Maze2DLearning, DcobReachesTheGoalWithin300EpisodesAndRadialActionsRiseFarSlower) {
  const Curve d = learn("maze2d/dcob.json");
  const Curve r = learn("maze2d/radial.json");
  const Curve w = learn("maze2d/wf_radial.json");
  EXPECT_LT(d.early, -0.3);
  EXPECT_GT(d.late, 0.85);
  for (const Curve& c : {r, w}) {
    EXPECT_GT(c.late - c.early, 0.08) << "early " << c.early << ", late " << c.late;
    EXPECT_LT(c.late, 0.2);
    EXPECT_GT(d.late - c.late, 0.6) << "DCOB " << d.late << ", radial " << c.late;
  }
}

TEST(Maze2DLearning, TutorialGraphFindsTheGoalWithin500Episodes) {
  const Curve c = learn("tutorial/maze2d_radial.json", 500);
  EXPECT_LT(c.early, -0.3);
  EXPECT_GT(c.late, 0.85);
}

}  // namespace
}  // namespace skygraph
