// Every graph under graphs/ validates, runs a few episodes, and resumes bit for bit.
#include <gtest/gtest.h>

#include "engine/file/graph_file.h"
#include "tests/support/run_helpers.h"
#include "tests/support/shipped_graphs.h"

namespace skygraph {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> shippedGraphs() { return test::shippedGraphFiles(); }

class ShippedGraph : public ::testing::TestWithParam<fs::path> {};

TEST_P(ShippedGraph, Validates) {
  LoadResult r = loadGraphFile(GetParam(), test::registry());
  EXPECT_TRUE(r.ok()) << formatProblems(r.problems);
  EXPECT_FALSE(r.description.empty()) << "a shipped graph explains itself in \"description\"";
}

TEST_P(ShippedGraph, ResumedRunEqualsUninterruptedRun) {
  const std::string name = GetParam().stem().string();
  RunOptions o;
  o.graph_file = GetParam();
  // The humanoid's 20 s episodes and the King Spider's 50 s ones are cut to 1 s here: this test
  // is about resuming, and the robot graphs would otherwise take minutes.
  const Json g = Json::parse(test::readText(GetParam()));
  const std::string path = GetParam().string();
  const bool robot = path.find("humanoid") != std::string::npos ||
                     path.find("bioloid") != std::string::npos;
  if (robot && g.contains("params") &&
      g["params"].contains("max_time"))
    o.sets = {{"max_time", "1"}};
  const auto w = test::runWholeAndResumed(o, 6, 3, "shipped-" + name);
  ASSERT_EQ(w.error, "");
  EXPECT_EQ(test::csvWithoutWallTime(w.whole), test::csvWithoutWallTime(w.parts));
}

INSTANTIATE_TEST_SUITE_P(Graphs, ShippedGraph, ::testing::ValuesIn(shippedGraphs()),
                         [](const auto& p) {
                           std::string s = p.param.parent_path().filename().string() + "_" +
                                           p.param.stem().string();
                           for (char& ch : s)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return s;
                         });

}  // namespace
}  // namespace skygraph
