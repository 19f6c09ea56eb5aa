// The chapter 5 nodes in shipped graphs: bad parameters and files refused where they are, a model
// that goes non-finite stopping the run by name, checkpoints resuming bit for bit, and learning
// as section 5.5.2 measures it.
#include <gtest/gtest.h>

#include <fstream>

#include "engine/file/graph_file.h"
#include "tests/support/run_helpers.h"

namespace skygraph {
namespace {

namespace fs = std::filesystem;

const fs::path kDyna = test::sourceDir() / "graphs/maze2d/dyna";

test::RunOutput run(const fs::path& graph, const std::string& name, long episodes,
                    std::vector<std::pair<std::string, std::string>> sets = {},
                    std::uint64_t seed = 1) {
  RunOptions o;
  o.graph_file = graph;
  o.out_dir = test::freshDir(name);
  o.episodes = episodes;
  o.seed = seed;
  o.sets = std::move(sets);
  return test::runGraph(o);
}

// A copy of dyna_mixfs.json (with its files) in a scratch folder, one node parameter changed.
fs::path mixfsWith(const std::string& dir_name, const std::string& node, const std::string& param,
                   const Json& value) {
  const fs::path dir = test::freshDir(dir_name);
  Json g = Json::parse(test::readText(kDyna / "dyna_mixfs.json"));
  for (Json& n : g["nodes"])
    if (n["id"] == node) n["params"][param] = value;
  std::ofstream(dir / "g.json") << g.dump(2);
  fs::create_directories(dir / "sources");
  fs::copy_file(kDyna / "sources/goal.json", dir / "sources/goal.json");
  return dir / "g.json";
}

TEST(DynaMGGraph, ThresholdsAndDepthOutsideTheirRangesAreRefusedWithTheirPlace) {
  for (auto [param, value] : {std::pair{"th1", Json(1.5)}, std::pair{"th2", Json(-0.2)},
                              std::pair{"n_pln", Json(-1)}}) {
    const fs::path g = mixfsWith(std::string("dyna-bad-") + param, "planner", param, value);
    LoadResult r = loadGraphFile(g, test::registry());
    ASSERT_FALSE(r.ok()) << param;
    const std::string text = formatProblems(r.problems);
    EXPECT_NE(text.find("g.json:"), std::string::npos) << text;
    EXPECT_NE(text.find("'" + std::string(param) + "'"), std::string::npos) << text;
    EXPECT_NE(text.find("planner"), std::string::npos) << text;
  }
}

TEST(DynaMGGraph, ARewardSourceOutsideTheStateSpaceIsRefusedAtLoad) {
  const fs::path g = mixfsWith("dyna-bad-source", "reward_model", "reward_sources",
                               "sources/outside.json");
  std::ofstream(g.parent_path() / "sources/outside.json")
      << "{\"skygraph_reward_sources\": 1,\n \"sources\": [{\"x\": [0.75, 4.0], \"reward\": 1}]}\n";
  LoadResult r = loadGraphFile(g, test::registry());
  ASSERT_FALSE(r.ok());
  const std::string text = formatProblems(r.problems);
  EXPECT_NE(text.find("reward_sources"), std::string::npos) << text;
  EXPECT_NE(text.find("outside.json:2:20: source 0: x = (0.75, 4) lies outside the state space"),
            std::string::npos)
      << text;
}

TEST(DynaMGGraph, AModelFileOfOtherDimensionsIsRefusedNamingNodeAndParameter) {
  const fs::path g = mixfsWith("dyna-bad-reuse", "dynamics", "reuse_file", "other.json");
  std::ofstream(g.parent_path() / "other.json")
      << R"({"skygraph_model": 1, "kind": "MixFS", "state_dimension": 3, "actions": 4,
             "A": [[[0,0,0],[0,0,0],[0,0,0]], [[0,0,0],[0,0,0],[0,0,0]], [[0,0,0],[0,0,0],[0,0,0]],
                   [[0,0,0],[0,0,0],[0,0,0]]], "d": [[0,0,0], [0,0,0], [0,0,0], [0,0,0]]})";
  auto r = run(g, "dyna-bad-reuse-run", 1);
  // Refused as the run starts, before the first episode: bad input.
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("module 'dynamics'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("parameter 'reuse_file': the model in 'other.json' has a 3-dimensional "
                       "state and 4 actions; this one has 2 and 4"),
            std::string::npos)
      << r.err;
}

TEST(DynaMGGraph, AModelThatBecomesNonFiniteStopsTheRunNamingTheNode) {
  const fs::path g = mixfsWith("dyna-inf", "dynamics", "reuse_file", "huge.json");
  // A_a = 1e308 I and d_a = 1.79e308: x + A_a x + d_a overflows at the first action.
  std::string a = "[[1e308, 0], [0, 1e308]]", d = "[1.79e308, 1.79e308]";
  std::ofstream(g.parent_path() / "huge.json")
      << "{\"skygraph_model\": 1, \"kind\": \"MixFS\", \"state_dimension\": 2, \"actions\": 4, "
         "\"A\": [" + a + "," + a + "," + a + "," + a + "], \"d\": [" + d + "," + d + "," + d + "," + d + "]}";
  auto r = run(g, "dyna-inf-run", 2);
  EXPECT_EQ(r.code, kExitRunFailed);
  EXPECT_NE(r.err.find("module 'dynamics'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no longer finite"), std::string::npos) << r.err;
}

TEST(DynaMGGraph, AMixFSModelRefusesToRunWithoutTheState) {
  const fs::path dir = test::freshDir("dyna-no-state");
  Json g = Json::parse(test::readText(kDyna / "dyna_mixfs.json"));
  Json links = Json::array();
  for (const Json& l : g["links"])
    if (l["to"] != "planner.state") links.push_back(l);
  g["links"] = links;
  std::ofstream(dir / "g.json") << g.dump(2);
  auto r = run(dir / "g.json", "dyna-no-state-run", 1);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("the dynamics model learns over the state: link `state`"),
            std::string::npos)
      << r.err;
}

// terminal_model "zero": the transition that ends an episode teaches phi' = 0. After one episode
// (ended out of the plane or at the goal) the two runs took the same steps, so their Simple
// models (unconstrained here, to keep the update linear) differ by exactly the last update's
// alpha phi(x') phi(x)^T: nonnegative, and not zero.
TEST(DynaMGGraph, ATerminalModelOfZeroTeachesThatNothingFollowsTheEnd) {
  const fs::path dir = test::freshDir("dyna-terminal");
  Json g = Json::parse(test::readText(kDyna / "dyna_simple.json"));
  for (Json& n : g["nodes"])
    if (n["id"] == "dynamics") n["params"]["constrain"] = false;
  std::ofstream(dir / "g.json") << g.dump(2);
  auto learnedF = [&](const std::string& terminal) {
    RunOptions o;
    o.graph_file = dir / "g.json";
    o.out_dir = dir / terminal;
    o.episodes = 1;
    o.seed = 1;
    o.sets = {{"terminal_model", "\"" + terminal + "\""}};
    auto r = test::runGraph(o);
    EXPECT_EQ(r.code, kExitOk) << r.err;
    const Json cp = Json::parse(test::readText(o.out_dir / "checkpoints/episode-00000001.json"));
    std::vector<Eigen::MatrixXd> f;
    for (const Json& m : cp["modules"]["dynamics"]["state"]["model"]["F"]) {
      Eigen::MatrixXd x;
      EXPECT_FALSE(fromJson(m, x));
      f.push_back(x);
    }
    return f;
  };
  const auto seen = learnedF("observed"), zero = learnedF("zero");
  ASSERT_EQ(seen.size(), 4u);
  ASSERT_EQ(zero.size(), 4u);
  double largest = 0;
  int changed = 0;
  for (size_t a = 0; a < 4; ++a) {
    const Eigen::MatrixXd d = seen[a] - zero[a];
    EXPECT_GE(d.minCoeff(), -1e-12) << "action " << a;
    largest = std::max(largest, d.maxCoeff());
    changed += d.cwiseAbs().maxCoeff() > 0;
  }
  EXPECT_GT(largest, 1e-3);
  EXPECT_EQ(changed, 1) << "only the last action's F_a differs";
}

// Section 5.5.2 in the easy maze, 5 seeds x 20 episodes (the sweep of figure 5.2 runs 25 x 200):
// planning learns the path well before Q(0) does. Measured over these seeds and episodes, mean
// return: Q(0) -0.191, Dyna-MG (MixFS) 0.227, (MixFS, reuse) with GOAL_OUT_RWD_SRC 0.624, MixFS
// with Q(lambda) 0.425. Each bound asks for about half the measured gap.
TEST(DynaMGLearning, MixFSPlanningLearnsTheEasyMazeFasterThanQZero) {
  auto mean20 = [](const fs::path& graph, const std::string& name,
                   std::vector<std::pair<std::string, std::string>> sets) {
    double sum = 0;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      RunOptions o;
      o.graph_file = graph;
      o.out_dir = test::freshDir(name + std::to_string(seed));
      o.episodes = 20;
      o.seed = seed;
      o.sets = sets;
      auto r = test::runGraph(o);
      EXPECT_EQ(r.code, kExitOk) << r.err;
      const auto returns = episodeReturns(o.out_dir);
      EXPECT_EQ(returns.size(), 20u);
      sum += test::mean(returns, 0, returns.size());
    }
    return sum / 5;
  };
  const double q0 = mean20(kDyna / "q0.json", "dyna-learn-q0-", {});
  const double mixfs = mean20(kDyna / "dyna_mixfs.json", "dyna-learn-mixfs-", {});
  const double reuse =
      mean20(kDyna / "dyna_mixfs.json", "dyna-learn-reuse-",
             {{"reuse_file", "\"models/mixfs_open_plane.json\""},
              {"reward_sources", "\"sources/goal_out.json\""}});
  // Dyna-MG with Peng's Q(lambda) in place of Q(0) (chapter 6's LS-planning).
  const double with_lambda = mean20(kDyna / "dyna_mixfs.json", "dyna-learn-lambda-", {{"lambda", "0.9"}});
  EXPECT_GT(mixfs, q0 + 0.2) << "Q(0) " << q0 << ", MixFS " << mixfs;
  EXPECT_GT(with_lambda, q0 + 0.2) << "Q(0) " << q0 << ", MixFS with Q(lambda) " << with_lambda;
  EXPECT_GT(reuse, mixfs + 0.2) << "MixFS " << mixfs << ", reuse with GOAL_OUT " << reuse;
}

}  // namespace
}  // namespace skygraph
