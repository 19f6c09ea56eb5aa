// The dynamics-based allocation (section 2.3.3) as the shipped collection graph runs it, short
// enough to reach its fit: 2 episodes of 0.5 s of random motions at dt = 5 ms are 100 control
// steps each, and a sample needs the step before it, so 2 x 99 = 198 samples. The fit then
// writes the BF file the -Dyn graphs read, over the 5-DoF state (11 + 2 * 5 = 21 values).
#include <gtest/gtest.h>

#include <fstream>

#include "nodes/bf/dynamics_allocation_node.h"
#include "tests/support/run_helpers.h"

namespace skygraph {
namespace {

namespace fs = std::filesystem;

TEST(DynamicsAllocation, TwoShortEpisodesAreFittedAndSavedAsBfs) {
  const fs::path dir = test::freshDir("dynamics-allocation-fit");
  Json g =
      Json::parse(test::readText(test::sourceDir() / "graphs/humanoid/collect/5dof_random.json"));
  for (Json& n : g["nodes"])
    if (n["id"] == "dyn") n["params"].update({{"units", 6}, {"max_iterations", 15}});
  std::ofstream(dir / "collect.json") << g.dump(1);
  RunOptions o;
  o.graph_file = dir / "collect.json";
  o.out_dir = dir / "run";
  o.episodes = 3;  // the third records nothing more
  o.sets = {{"episodes", "2"}, {"max_time", "0.5"}};
  const auto r = test::runGraph(o);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const std::string events = test::readText(dir / "run" / "events.jsonl");
  EXPECT_NE(events.find("BFs to 198 samples"), std::string::npos) << events;
  // The file as written (read as JSON: on so little data EM leaves a BF's covariance singular,
  // which the BF reader refuses; reported with issue 17's results, the EM fit is not this
  // test's).
  const Json file = Json::parse(test::readText(dir / "run" / "dynamics_bfs.json"));
  EXPECT_EQ(file.at("allocation"), "dynamics");
  EXPECT_EQ(file.at("dimension"), 21);
  EXPECT_NE(file.at("state").get<std::string>().find("5-DoF"), std::string::npos)
      << file.at("state");
  ASSERT_FALSE(file.at("bfs").empty());
  for (const Json& b : file.at("bfs")) {
    EXPECT_EQ(b.at("mu").size(), 21u);
    EXPECT_EQ(b.at("sigma").size(), 21u);
  }
}

}  // namespace
}  // namespace skygraph
