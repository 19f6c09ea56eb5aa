#include "nodes/rl/q_lambda_node.h"

#include <gtest/gtest.h>

#include <limits>

#include "engine/core/run_failure.h"
#include "engine/file/graph_file.h"
#include "engine/run/episode_loop.h"
#include "nodes/register_all.h"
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

// Hears what the maze, DCOB and the learner send, to account for every reward and action.
class Ledger final : public Module {
 public:
  static NodeInfo info() { return {"TestLedger", "test", "Records rewards and actions."}; }
  Slot<double> reward{this, "reward", handler<&Ledger::onReward>, "."};
  Slot<Trigger> action_end{this, "action_end", handler<&Ledger::onActionEnd>, "."};
  Slot<ActionIndex> action{this, "action", handler<&Ledger::onAction>, "."};
  Slot<model::Transition> transition{this, "transition", handler<&Ledger::onTransition>, "."};

  double rewards = 0;             // the maze's rewards, summed
  double learned_rewards = 0;     // the R_n of every update, summed
  long ends = 0, chosen = 0, updates = 0;
  void clear() {
    rewards = learned_rewards = 0;
    ends = chosen = updates = 0;
  }

 private:
  void onReward(const double& r) { rewards += r; }
  void onActionEnd() { ++ends; }
  void onAction(const ActionIndex&) { ++chosen; }
  void onTransition(const model::Transition& t) {
    learned_rewards += t.reward;
    ++updates;
  }
};

// Every control step's reward reaches the return and exactly one action's R_n (eq. 4.40's sum
// per action), and every action the learner picks is counted and learned from once.
TEST(QLambdaNode, EveryActionIsCountedAndRewardsSumToTheReturn) {
  NodeRegistry reg;
  registerAllNodes(reg);
  reg.add<Ledger>();
  LoadOptions o;
  o.seed = 1;
  LoadResult r = loadGraphFile(test::sourceDir() / "graphs/maze2d/dcob.json", reg, o);
  ASSERT_TRUE(r.ok()) << formatProblems(r.problems);
  auto* ledger = static_cast<Ledger*>(&r.graph->add(reg.create("TestLedger"), "ledger"));
  for (auto [f, t] : {std::pair{"maze.reward", "ledger.reward"},
                      {"dcob.action_end", "ledger.action_end"}, {"learner.action", "ledger.action"},
                      {"learner.transition", "ledger.transition"}})
    ASSERT_EQ(r.graph->connect(f, t), std::nullopt) << f << " -> " << t;
  r.graph->resetAll();
  auto* loop = static_cast<EpisodeLoop*>(r.graph->find("loop"));
  for (long episode = 0; episode < 4; ++episode) {
    ledger->clear();
    const EpisodeResult e = loop->runEpisode(episode);
    SCOPED_TRACE("episode " + std::to_string(episode) + " ended by " + e.end_reason);
    EXPECT_GT(e.actions, 1);
    EXPECT_LE(e.actions, e.steps);
    EXPECT_DOUBLE_EQ(ledger->rewards, e.total_return);
    EXPECT_NEAR(ledger->learned_rewards, e.total_return, 1e-9);
    EXPECT_EQ(ledger->chosen, e.actions);
    EXPECT_EQ(ledger->updates, e.actions);
    // Each action but the last ends by action_end; the episode's end closes the last one.
    EXPECT_EQ(ledger->ends, e.actions - 1);
    EXPECT_TRUE(e.end_reason == "goal" || e.end_reason == "out_of_plane" ||
                e.end_reason == "max_time")
        << e.end_reason;
    EXPECT_LE(e.sim_time, 12.0 + 0.011);
  }
}

}  // namespace
}  // namespace skygraph
