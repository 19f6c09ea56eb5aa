#include "nodes/bf/bf_file.h"

#include <gtest/gtest.h>

#include <fstream>

#include "engine/file/graph_file.h"
#include "tests/support/run_helpers.h"
#include "tests/support/test_registry.h"

namespace skygraph {
namespace {

namespace fs = std::filesystem;

std::vector<bf::Gaussian> twoBfs() {
  bf::Gaussian a{Eigen::Vector2d(0.1, -0.2), Eigen::Matrix2d::Identity() * 0.04};
  bf::Gaussian b{Eigen::Vector2d(-0.5, 0.25), Eigen::Matrix2d::Identity() * 0.09};
  b.sigma(0, 1) = b.sigma(1, 0) = 0.01;
  return {a, b};
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

TEST(BfFile, RoundTripKeepsEveryDigit) {
  const fs::path dir = test::freshDir("bf-file-roundtrip");
  const auto bfs = twoBfs();
  ASSERT_EQ(bf::writeBfFile(dir / "bfs.json", bfs, "test"), "");
  std::vector<bf::Gaussian> back;
  std::string error;
  ASSERT_TRUE(bf::readBfFile(dir / "bfs.json", back, error)) << error;
  ASSERT_EQ(back.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(back[k].mu, bfs[k].mu);
    EXPECT_EQ(back[k].sigma, bfs[k].sigma);
  }
}

TEST(BfFile, BadFilesAreRefusedWithWhatAndWhere) {
  const fs::path dir = test::freshDir("bf-file-bad");
  std::vector<bf::Gaussian> bfs;
  std::string e;
  EXPECT_FALSE(bf::readBfFile(dir / "none.json", bfs, e));
  EXPECT_NE(e.find("none.json': cannot read the file: it does not exist"), std::string::npos) << e;
  writeText(dir / "text.json", "not json");
  EXPECT_FALSE(bf::readBfFile(dir / "text.json", bfs, e));
  EXPECT_NE(e.find("is not a JSON object"), std::string::npos) << e;
  writeText(dir / "dim.json", R"({"skygraph_bfs": 1, "dimension": 2, "bfs": [
      {"mu": [0, 0], "sigma": [[1, 0], [0, 1]]}, {"mu": [0, 0, 0], "sigma": [[1, 0], [0, 1]]}]})");
  EXPECT_FALSE(bf::readBfFile(dir / "dim.json", bfs, e));
  EXPECT_NE(e.find("BF 1: mu and sigma must have dimension 2 (mu has 3, sigma is 2x2)"),
            std::string::npos)
      << e;
  writeText(dir / "singular.json", R"({"skygraph_bfs": 1, "dimension": 2, "bfs": [
      {"mu": [0, 0], "sigma": [[1, 1], [1, 1]]}]})");
  EXPECT_FALSE(bf::readBfFile(dir / "singular.json", bfs, e));
  EXPECT_NE(e.find("singular.json': BF 0"), std::string::npos) << e;
  EXPECT_TRUE(bfs.empty());
}

// The shipped 3-DoF crawling graph with its BFs read from a file of another dimension.
std::string graphWithBfFile(const std::string& file) {
  Json g = Json::parse(test::readText(test::sourceDir() / "graphs/humanoid/crawl/3dof_grid_dcob.json"));
  for (Json& n : g["nodes"])
    if (n["id"] == "bf") n["params"] = {{"allocation", "file"}, {"bf_file", file}};
  return g.dump(1);
}

// One episode of 50 ms of `graph`, into the run directory `out`.
RunOptions shortRun(const fs::path& graph, const fs::path& out) {
  RunOptions o;
  o.graph_file = graph;
  o.episodes = 1;
  o.sets = {{"max_time", "0.05"}};
  o.out_dir = out;
  return o;
}

TEST(BfFile, SpringDamperRunSavesBfsThatALaterRunReads) {
  const fs::path dir = test::freshDir("bf-file-sprdmp");
  RunOptions o = shortRun(test::sourceDir() / "graphs/humanoid/crawl/5dof_sprdmp_dcob.json", dir / "run");
  auto r = test::runGraph(o);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  std::vector<bf::Gaussian> bfs;
  std::string error;
  ASSERT_TRUE(bf::readBfFile(dir / "run" / "bfs.json", bfs, error)) << error;
  EXPECT_EQ(bfs.size(), 300u);
  EXPECT_EQ(bfs.front().mu.size(), 5);

  // Saved 5-D BFs fed a 3-D state: refused before the first episode, naming the parameter.
  fs::copy_file(dir / "run" / "bfs.json", dir / "bfs5.json");
  writeText(dir / "mismatch.json", graphWithBfFile("bfs5.json"));
  o.graph_file = dir / "mismatch.json";
  o.out_dir = dir / "mismatch-run";
  r = test::runGraph(o);
  EXPECT_NE(r.code, kExitOk);
  EXPECT_NE(r.err.find("parameter 'bf_file': the BFs of 'bfs5.json' have dimension 5, but "
                       "`state` has 3 values"),
            std::string::npos)
      << r.err;
}

// A run that reads the BFs another run allocated and saved uses exactly those BFs, so with the
// same seed it repeats that run's episodes: allocation "file" is how a BF set is reused
// (section 2.3.3's dynamics-based and spring-damper allocations are costly to repeat).
TEST(BfFile, ARunOnSavedBfsHasTheSameBfsAndTheSameEpisodes) {
  const fs::path dir = test::freshDir("bf-file-reuse");
  const fs::path shipped = test::sourceDir() / "graphs/humanoid/crawl/5dof_sprdmp_dcob.json";
  RunOptions o = shortRun(shipped, dir / "allocated");
  o.episodes = 2;
  o.sets = {{"max_time", "0.3"}};
  auto r = test::runGraph(o);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  fs::copy_file(dir / "allocated" / "bfs.json", dir / "saved.json");

  Json g = Json::parse(test::readText(shipped));
  for (Json& n : g["nodes"])
    if (n["id"] == "bf") {
      n["params"]["allocation"] = "file";
      n["params"]["bf_file"] = "saved.json";
    }
  writeText(dir / "reuse.json", g.dump(1));
  o.graph_file = dir / "reuse.json";
  o.out_dir = dir / "reused";
  r = test::runGraph(o);
  ASSERT_EQ(r.code, kExitOk) << r.err;

  std::vector<bf::Gaussian> allocated, reused;
  std::string error;
  ASSERT_TRUE(bf::readBfFile(dir / "allocated" / "bfs.json", allocated, error)) << error;
  ASSERT_TRUE(bf::readBfFile(dir / "reused" / "bfs.json", reused, error)) << error;
  ASSERT_EQ(reused.size(), allocated.size());
  for (size_t k = 0; k < allocated.size(); ++k) {
    EXPECT_EQ(reused[k].mu, allocated[k].mu) << "BF " << k;
    EXPECT_EQ(reused[k].sigma, allocated[k].sigma) << "BF " << k;
  }
  const std::string episodes = test::csvWithoutWallTime(dir / "allocated");
  EXPECT_EQ(std::count(episodes.begin(), episodes.end(), '\n'), 3) << episodes;
  EXPECT_EQ(test::csvWithoutWallTime(dir / "reused"), episodes);
}

// The 3-DoF crawling graph with its DoF node's state convention and its BF node's parameters.
std::string graphWith(const std::string& convention, const Json& bf_params) {
  Json g = Json::parse(test::readText(test::sourceDir() / "graphs/humanoid/crawl/3dof_grid_dcob.json"));
  for (Json& n : g["nodes"]) {
    if (n["id"] == "dof") n["params"]["state_convention"] = convention;
    if (n["id"] == "bf") n["params"].update(bf_params);
  }
  return g.dump(1);
}

// The file records the state its BFs were allocated over; one of the same size but another
// state convention is refused before the first episode, and read where the convention agrees.
TEST(BfFile, ABfFileRecordsItsStateAndOneForAnotherConventionIsRefused) {
  const fs::path dir = test::freshDir("bf-file-convention");
  writeText(dir / "save.json", graphWith("mean", {{"save_bfs", "bfs.json"}}));
  RunOptions o = shortRun(dir / "save.json", dir / "save-run");
  auto r = test::runGraph(o);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  std::vector<bf::Gaussian> bfs;
  std::string error, state;
  ASSERT_TRUE(bf::readBfFile(dir / "save-run" / "bfs.json", bfs, error, &state)) << error;
  EXPECT_EQ(state, "HumanoidDoF joint angles, 3-DoF, state_convention mean");
  EXPECT_EQ(bfs.size(), 125u);
  fs::copy_file(dir / "save-run" / "bfs.json", dir / "bfs_mean.json");

  writeText(dir / "other.json", graphWith("representative", {{"allocation", "file"}, {"bf_file", "bfs_mean.json"}}));
  o.graph_file = dir / "other.json";
  o.out_dir = dir / "other-run";
  r = test::runGraph(o);
  EXPECT_EQ(r.code, kExitBadInput) << r.err;
  EXPECT_NE(r.err.find("module 'bf': parameter 'bf_file': the BFs of 'bfs_mean.json' were "
                       "allocated over \"HumanoidDoF joint angles, 3-DoF, state_convention mean\", "
                       "but `state` is \"HumanoidDoF joint angles, 3-DoF, state_convention "
                       "representative\""),
            std::string::npos)
      << r.err;
  // Refused before the first episode: the run directory holds no episode.
  EXPECT_EQ(test::readText(dir / "other-run" / "episodes.csv").find('\n') + 1,
            test::readText(dir / "other-run" / "episodes.csv").size());

  writeText(dir / "same.json", graphWith("mean", {{"allocation", "file"}, {"bf_file", "bfs_mean.json"}}));
  o.graph_file = dir / "same.json";
  o.out_dir = dir / "same-run";
  r = test::runGraph(o);
  EXPECT_EQ(r.code, kExitOk) << r.err;
  // A "state" that is not a text is a bad file.
  writeText(dir / "bad_state.json", R"({"skygraph_bfs": 1, "dimension": 1, "state": 3, "bfs": [
      {"mu": [0], "sigma": [[1]]}]})");
  EXPECT_FALSE(bf::readBfFile(dir / "bad_state.json", bfs, error));
  EXPECT_NE(error.find("bad_state.json': \"state\" must be a text"), std::string::npos) << error;
}

TEST(BfFile, MissingBfFileIsALoadError) {
  const fs::path dir = test::freshDir("bf-file-missing");
  writeText(dir / "g.json", graphWithBfFile("no_such_bfs.json"));
  LoadResult lr = loadGraphFile(dir / "g.json", test::registry());
  ASSERT_FALSE(lr.ok());
  const std::string text = formatProblems(lr.problems);
  EXPECT_NE(text.find("node 'bf' (NGnet): parameter 'bf_file': BF file '"), std::string::npos)
      << text;
  EXPECT_NE(text.find("no_such_bfs.json': cannot read the file: it does not exist"),
            std::string::npos)
      << text;
}

}  // namespace
}  // namespace skygraph
