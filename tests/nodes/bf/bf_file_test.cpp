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

TEST(BfFile, SpringDamperRunSavesBfsThatALaterRunReads) {
  const fs::path dir = test::freshDir("bf-file-sprdmp");
  RunOptions o;
  o.graph_file = test::sourceDir() / "graphs/humanoid/crawl/5dof_sprdmp_dcob.json";
  o.episodes = 1;
  o.sets = {{"max_time", "0.05"}};
  o.out_dir = dir / "run";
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
