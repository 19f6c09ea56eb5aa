// Fitted Q iteration (section 2.1.2, eqs. 2.2-2.3): one iteration on a 2-feature, 2-action LinearQ
// computed by hand, the sample memory's ranking and bounds, a checkpoint of the memory resuming
// bit for bit, and bad parameters refused where the graph file gives them.
#include "nodes/rl/fitted_q.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "engine/file/graph_file.h"
#include "nodes/fa/linear_q.h"
#include "tests/support/run_helpers.h"

namespace skygraph {
namespace {

namespace fs = std::filesystem;

const Eigen::VectorXd kE0 = Eigen::Vector2d(1, 0), kE1 = Eigen::Vector2d(0, 1);

// Episodes, in the order they end:
//   C, return -1:  (1, 1), a 1, R -1, terminal
//   A, return 1.5: (1, 0), a 1, R 0.5 -> (0, 1);  (0, 1), a 0, R 1, terminal
//   B, return 0.5: (0.5, 0.5), a 0, R 0.5 -> (1, 0)
// With N_smp = 2 the iteration learns from A then B; C, the lowest return, is left out.
rl::SampleMemory handMemory() {
  rl::SampleMemory m(3, 100);
  m.add(Eigen::Vector2d(1, 1), 1, nullptr, -1, nullptr);
  m.endEpisode(-1);
  m.add(kE0, 1, nullptr, 0.5, &kE1);
  m.add(kE1, 0, nullptr, 1, nullptr);
  m.endEpisode(1.5);
  m.add(Eigen::Vector2d(0.5, 0.5), 0, nullptr, 0.5, &kE0);
  m.endEpisode(0.5);
  return m;
}

// theta_0 = (1, 0), theta_1 = (0, 2): Q(x, 0) = phi_1, Q(x, 1) = 2 phi_2.
fa::LinearQ handQ() {
  fa::LinearQ q(2, 2);
  q.actionParameters(0) = Eigen::Vector2d(1, 0);
  q.actionParameters(1) = Eigen::Vector2d(0, 2);
  return q;
}

rl::FQIConfig handConfig(int passes) {
  rl::FQIConfig c;
  c.gamma = 0.9;
  c.alpha = 0.5;
  c.n_smp = 2;
  c.passes = passes;
  return c;
}

TEST(FittedQ, OneIterationMatchesTheHandComputation) {
  fa::LinearQ q = handQ();
  rl::FittedQ fqi(q, handConfig(1));
  const rl::FQIResult r = fqi.iterate(handMemory());
  // Eq. 2.3 with theta frozen:
  //   o_1 = 0.5 + 0.9 max(Q((0,1),0) = 0, Q((0,1),1) = 2) = 2.3
  //   o_2 = 1 (terminal)
  //   o_3 = 0.5 + 0.9 max(Q((1,0),0) = 1, Q((1,0),1) = 0) = 1.4
  // Errors of Q_{N-1}: 2.3 - 0, 1 - 0, 1.4 - 0.5, so the mean square is (5.29 + 1 + 0.81) / 3.
  EXPECT_EQ(r.samples, 3);
  EXPECT_NEAR(r.mean_squared_error, 7.1 / 3, 1e-15);
  // Gradient descent, alpha 0.5, in memory order:
  //   F_1: theta_1 += 0.5 (2.3 - 0) (1, 0)          -> theta_1 = (1.15, 2)
  //   F_2: theta_0 += 0.5 (1 - 0) (0, 1)            -> theta_0 = (1, 0.5)
  //   F_3: Q = 0.75; theta_0 += 0.5 (1.4 - 0.75) (0.5, 0.5) -> theta_0 = (1.1625, 0.6625)
  // Had o_3 been built after F_1's update it would be 0.5 + 0.9 * 1.15 = 1.535, not 1.4.
  EXPECT_NEAR(q.actionParameters(0)[0], 1.1625, 1e-15);
  EXPECT_NEAR(q.actionParameters(0)[1], 0.6625, 1e-15);
  EXPECT_NEAR(q.actionParameters(1)[0], 1.15, 1e-15);
  EXPECT_NEAR(q.actionParameters(1)[1], 2.0, 1e-15);
}

TEST(FittedQ, EveryPassFitsTheSameTargets) {
  fa::LinearQ q = handQ();
  rl::FittedQ fqi(q, handConfig(2));
  fqi.iterate(handMemory());
  // Pass 2 from the state after pass 1, targets still 2.3, 1, 1.4:
  //   F_1: Q = 1.15; theta_1[0] += 0.5 * 1.15              -> 1.725
  //   F_2: Q = 0.6625; theta_0[1] += 0.5 * 0.3375          -> 0.83125
  //   F_3: Q = 0.5 (1.1625 + 0.83125) = 0.996875; theta_0 += 0.5 * 0.403125 * (0.5, 0.5)
  //        -> theta_0 = (1.26328125, 0.93203125)
  EXPECT_NEAR(q.actionParameters(0)[0], 1.26328125, 1e-15);
  EXPECT_NEAR(q.actionParameters(0)[1], 0.93203125, 1e-15);
  EXPECT_NEAR(q.actionParameters(1)[0], 1.725, 1e-15);
  EXPECT_NEAR(q.actionParameters(1)[1], 2.0, 1e-15);
}

TEST(FittedQ, ConfigOutsideItsRangesIsRefused) {
  fa::LinearQ q(2, 2);
  for (auto change :
       {+[](rl::FQIConfig& c) { c.alpha = 1.5; }, +[](rl::FQIConfig& c) { c.gamma = -0.1; },
        +[](rl::FQIConfig& c) { c.n_smp = 0; }, +[](rl::FQIConfig& c) { c.passes = 0; }}) {
    rl::FQIConfig c;
    change(c);
    EXPECT_THROW(rl::FittedQ(q, c), std::invalid_argument);
  }
  EXPECT_THROW(rl::SampleMemory(0, 10), std::invalid_argument);
  EXPECT_THROW(rl::SampleMemory(2, 0), std::invalid_argument);
}

// One four-tuple per episode whose reward marks which episode it came from.
void addEpisode(rl::SampleMemory& m, double total_return, double mark, int tuples = 1) {
  for (int i = 0; i < tuples; ++i) m.add(kE0, 0, nullptr, mark, &kE1);
  m.endEpisode(total_return);
}

std::vector<double> marks(const rl::SampleMemory& m) {
  std::vector<double> out;
  for (const auto& e : m.episodes()) out.push_back(e.samples.front().reward);
  return out;
}

TEST(SampleMemory, RanksByReturnAndDropsTheLowestFirst) {
  rl::SampleMemory m(3, 100);
  addEpisode(m, 1, 10);
  addEpisode(m, 3, 30);
  addEpisode(m, 2, 20);
  EXPECT_EQ(marks(m), (std::vector<double>{30, 20, 10}));
  addEpisode(m, 0.5, 5);
  EXPECT_EQ(marks(m), (std::vector<double>{30, 20, 10})) << "the new lowest is dropped";
  addEpisode(m, 2, 21);
  EXPECT_EQ(marks(m), (std::vector<double>{30, 21, 20})) << "equal returns: the newer first";
  addEpisode(m, 2, 22);
  EXPECT_EQ(marks(m), (std::vector<double>{30, 22, 21})) << "equal returns: the older dropped";
  EXPECT_EQ(m.sampleCount(), 3);
}

TEST(SampleMemory, KeepsAtMostMaxSamplesFourTuples) {
  rl::SampleMemory m(5, 4);
  addEpisode(m, 5, 50, 2);
  addEpisode(m, 1, 10, 2);
  EXPECT_EQ(m.sampleCount(), 4);
  // The running episode's first four-tuple needs room: episode 10 (the lowest) goes.
  EXPECT_TRUE(m.add(kE1, 1, nullptr, 70, &kE0));
  EXPECT_EQ(marks(m), (std::vector<double>{50}));
  EXPECT_EQ(m.sampleCount(), 3);
  EXPECT_TRUE(m.add(kE1, 1, nullptr, 70, &kE0));
  EXPECT_TRUE(m.add(kE1, 1, nullptr, 70, &kE0));  // episode 50 goes
  EXPECT_TRUE(m.episodes().empty());
  EXPECT_TRUE(m.add(kE1, 1, nullptr, 70, &kE0));
  EXPECT_EQ(m.sampleCount(), 4);
  EXPECT_FALSE(m.add(kE1, 1, nullptr, 70, &kE0)) << "the running episode alone fills it";
  EXPECT_EQ(m.sampleCount(), 4);
  m.endEpisode(7);
  ASSERT_EQ(m.episodes().size(), 1u);
  EXPECT_EQ(m.episodes().front().samples.size(), 4u);
  EXPECT_EQ(m.sampleCount(), 4);
}

TEST(SampleMemory, RestoreRefusesWhatBreaksItsBounds) {
  rl::SampleMemory m(2, 3);
  rl::SampleEpisode low{1, {rl::FourTuple{kE0, 0, {}, 1, kE1, false}}};
  rl::SampleEpisode high{2, {rl::FourTuple{kE0, 0, {}, 2, kE1, false}}};
  EXPECT_THROW(m.restore({low, high}, {}), std::invalid_argument) << "out of rank";
  EXPECT_THROW(m.restore({high, low, low}, {}), std::invalid_argument) << "3 episodes > 2";
  rl::SampleEpisode two{0, {low.samples[0], low.samples[0]}};
  EXPECT_THROW(m.restore({high, low}, two), std::invalid_argument) << "4 four-tuples > 3";
  m.restore({high, low}, {});
  EXPECT_EQ(m.sampleCount(), 2);
}

const fs::path kGraph = test::sourceDir() / "graphs/maze2d/dcob_fqi.json";

// A copy of dcob_fqi.json with the FQI node's parameters changed.
fs::path graphWith(const std::string& dir_name, const Json& params) {
  const fs::path dir = test::freshDir(dir_name);
  Json g = Json::parse(test::readText(kGraph));
  for (Json& n : g["nodes"])
    if (n["id"] == "fqi")
      for (auto& [k, v] : params.items()) n["params"][k] = v;
  std::ofstream(dir / "g.json") << g.dump(2);
  return dir / "g.json";
}

// N_FQI 2 with a checkpoint after episode 3: the iteration after episode 4 learns from the
// memory the checkpoint carried, here one kept small enough to have dropped episodes.
TEST(FittedQIterationGraph, ResumedRunEqualsUninterruptedRun) {
  const fs::path g = graphWith(
      "fqi-resume-graph",
      {{"n_fqi", 2}, {"n_smp", 2}, {"memory_episodes", 2}, {"passes", 2}, {"alpha", 0.2}});
  RunOptions o;
  o.graph_file = g;
  const auto w = test::runWholeAndResumed(o, 8, 3, "fqi");
  ASSERT_EQ(w.error, "");
  const fs::path whole = w.whole;
  EXPECT_EQ(test::csvWithoutWallTime(w.parts), test::csvWithoutWallTime(whole));
  // Without the FQI iterations the same seed learns otherwise: the checkpointed memory mattered.
  o.episodes = 8;
  o.out_dir = test::freshDir("fqi-without");
  o.graph_file = graphWith("fqi-without-graph", {{"n_fqi", 1000}});
  auto d = test::runGraph(o);
  ASSERT_EQ(d.code, kExitOk) << d.err;
  EXPECT_NE(test::csvWithoutWallTime(o.out_dir), test::csvWithoutWallTime(whole));
}

// Wire-fitting: each four-tuple carries the wire's U as the learner chose it (the wires move
// afterwards), so the checkpoint carries it too.
TEST(FittedQIterationGraph, WireFittingResumesBitForBit) {
  const fs::path dir = test::freshDir("fqi-wf-graph");
  Json g = Json::parse(test::readText(test::sourceDir() / "graphs/maze2d/wf_dcob.json"));
  g["nodes"].push_back({{"id", "fqi"},
                        {"type", "FittedQIteration"},
                        {"params", {{"n_fqi", 2}, {"n_smp", 2}, {"memory_episodes", 2}}}});
  for (auto [from, to] :
       {std::pair{"q.avf", "fqi.avf"}, std::pair{"learner.transition", "fqi.transition"},
        std::pair{"loop.episode_end", "fqi.episode_end"}})
    g["links"].push_back({{"from", from}, {"to", to}});
  std::ofstream(dir / "g.json") << g.dump(2);
  RunOptions o;
  o.graph_file = dir / "g.json";
  o.episodes = 8;
  o.out_dir = test::freshDir("fqi-wf-whole");
  const fs::path whole = o.out_dir;
  auto a = test::runGraph(o);
  ASSERT_EQ(a.code, kExitOk) << a.err;
  o.episodes = 3;
  o.out_dir = test::freshDir("fqi-wf-parts");
  auto b = test::runGraph(o);
  ASSERT_EQ(b.code, kExitOk) << b.err;
  const Json checkpoint =
      Json::parse(test::readText(o.out_dir / "checkpoints/episode-00000003.json"));
  const Json& memory = checkpoint["modules"]["fqi"]["state"]["memory"];
  ASSERT_EQ(memory.size(), 2u) << "memory_episodes 2 of the 3 episodes";
  // WF-DCOB's U_i = (g_i, q_trg_i): an interval factor and a 2-D target.
  EXPECT_EQ(memory[0]["samples"][0]["u"].size(), 3u) << "the four-tuples keep u";
  auto c = test::resume(o.out_dir, 8);
  ASSERT_EQ(c.code, kExitOk) << c.err;
  EXPECT_EQ(test::csvWithoutWallTime(o.out_dir), test::csvWithoutWallTime(whole));
}

TEST(FittedQIterationGraph, BadParametersAreRefusedWithTheirPlace) {
  const std::regex place("g\\.json:[0-9]+:[0-9]+: ");
  for (auto [param, value, message] :
       {std::tuple{"memory_episodes", Json(5),
                   "an FQI sample memory too small for N_smp "
                   "episodes: 5 < n_smp 10"},
        std::tuple{"n_fqi", Json(0), ""}, std::tuple{"alpha", Json(1.5), ""}}) {
    const fs::path g = graphWith(std::string("fqi-bad-") + param, {{param, value}});
    LoadResult r = loadGraphFile(g, test::registry());
    ASSERT_FALSE(r.ok()) << param;
    const std::string text = formatProblems(r.problems);
    EXPECT_TRUE(std::regex_search(text, place)) << text;
    EXPECT_NE(text.find("fqi"), std::string::npos) << text;
    EXPECT_NE(text.find("parameter '" + std::string(param) + "'"), std::string::npos) << text;
    EXPECT_NE(text.find(message), std::string::npos) << text;
  }
}

}  // namespace
}  // namespace skygraph
