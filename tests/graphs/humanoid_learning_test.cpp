// Learning happens in a shipped HumanoidML-crawling graph: 3-DoF-Grid DCOB with the schedule of
// chapter 6's behavior modules (section 6.6.2: tau = 2 exp(-0.02 N_eps), alpha = max(0.05,
// 0.3 exp(-0.002 N_eps))), on ODE's quick stepper. Learning from scratch takes 84 episodes of
// falling first, too long for CI, so the test starts from a checkpoint of that run, partly
// trained, and requires the next episodes to reach returns that the same Q without learning, or
// a random policy, never reach. The checkpoint (tests/graphs/checkpoints/) was written by
//   skygraph-run run G --episodes 120 --seed 1 --checkpoint-every 10 --keep-checkpoints 20
// where G is graphs/humanoid/crawl/3dof_grid_dcob_ch6.json with the robot's "stepper": "quick".
// That run (seed 1) falls in every episode up to 83 (mean -38.15 over 0-49, at most 40.4 in
// 0-79) and crawls from episode 84 on (164.8, 259.3, 280.0, 282.3, ...). Measured from its
// checkpoint of episode 80, over episodes 80-87, with continueFromCheckpoint below:
//   learning (this test): mean 102.6, best 282.3 (the uninterrupted run's numbers exactly)
//   frozen (alpha 0, the same temperature schedule): mean -12.4, best 73.9
//   random (alpha 0, tau 1e6): mean -41.8, best -40.0
// The bounds, mean > 50 and best > 200, sit between: only learning in these eight episodes
// reaches them. The three together took 38 s of one core; this test about 19 s of it.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "engine/file/graph_file.h"
#include "engine/run/checkpoint.h"
#include "engine/run/episode_loop.h"
#include "tests/support/run_helpers.h"
#include "tests/support/test_registry.h"

namespace skygraph {
namespace {

constexpr long kFrom = 80;     // the checkpoint's episode
constexpr long kEpisodes = 8;  // run after it

struct Continued {
  double mean = 0;  // over the kEpisodes episodes
  double best = -1e9;
};

// The shipped graph, on quickstep, with the checkpoint's state; `learn` false freezes Q
// (alpha 0), and `tau` (if > 0) replaces the temperature (a large one: a random policy).
Continued continueFromCheckpoint(bool learn, double tau = 0) {
  Continued c;
  LoadOptions o;
  o.seed = 1;
  LoadResult r = loadGraphFile(test::sourceDir() / "graphs/humanoid/crawl/3dof_grid_dcob_ch6.json",
                               test::registry(), o);
  EXPECT_TRUE(r.ok()) << formatProblems(r.problems);
  if (!r.ok()) return c;
  Module* learner = r.graph->find("learner");
  EXPECT_EQ(r.graph->find("robot")->param("stepper")->set(Json("quick")), std::nullopt);
  if (!learn) {
    EXPECT_EQ(learner->param("alpha0")->set(Json(0.0)), std::nullopt);
    EXPECT_EQ(learner->param("alpha_min")->set(Json(0.0)), std::nullopt);
  }
  if (tau > 0) {
    EXPECT_EQ(learner->param("tau0")->set(Json(tau)), std::nullopt);
    EXPECT_EQ(learner->param("tau_decay")->set(Json(0.0)), std::nullopt);
  }
  Json ck;
  const std::string file = "tests/graphs/checkpoints/crawl_ch6_quick_episode-" +
                           std::string(8 - std::to_string(kFrom).size(), '0') +
                           std::to_string(kFrom) + ".json";
  const std::string why = openCheckpoint(test::readText(test::sourceDir() / file), ck);
  EXPECT_EQ(why, "") << file;
  if (!why.empty()) return c;
  EXPECT_EQ(ck.at("episodes_done").get<long>(), kFrom);
  r.graph->resetAll();
  // As a resumed run restores it (engine/run/runner.cpp): each module's stream and state.
  for (const auto& m : r.graph->modules()) {
    const Json& saved = ck.at("modules").at(m->id());
    Rng::State st{};
    for (size_t i = 0; i < st.size(); ++i) st[i] = saved.at("rng").at(i).get<std::uint64_t>();
    m->rng().setState(st);
    m->loadState(saved.at("state"));
  }
  auto* loop = static_cast<EpisodeLoop*>(r.graph->find("loop"));
  for (long e = kFrom; e < kFrom + kEpisodes; ++e) {
    const double ret = loop->runEpisode(e).total_return;
    c.mean += ret / kEpisodes;
    c.best = std::max(c.best, ret);
  }
  return c;
}

TEST(HumanoidLearning, ThreeDofGridDcobLearnsToCrawlFromAPartlyTrainedCheckpoint) {
  const Continued c = continueFromCheckpoint(true);
  std::printf("episodes %ld-%ld from the checkpoint: mean return %.3f, best %.3f\n", kFrom,
              kFrom + kEpisodes - 1, c.mean, c.best);
  EXPECT_GT(c.mean, 50.0);
  EXPECT_GT(c.best, 200.0);
}

}  // namespace
}  // namespace skygraph
