#include "sims/bioloid/bioloid_task.h"

#include <gtest/gtest.h>

#include "engine/file/graph_file.h"
#include "engine/run/episode_loop.h"
#include "tests/support/test_registry.h"

namespace skygraph {
namespace {

// A robot that approaches the wall at a constant speed and touches it at a given time.
class TestApproach final : public Module {
 public:
  static NodeInfo info() { return {"TestApproach", "test", "Constant v_IR, wall at touch_time."}; }
  Param<double> speed{this, "speed", 0.0, "v_IR."};
  Param<double> touch_time{this, "touch_time", 1e9, "When the wall is touched."};
  Slot<StepInfo> control_step{this, "control_step", handler<&TestApproach::onStep>, "."};
  OutPort<double> v_ir{this, "v_ir", &v_, "."};
  OutPort<bool> wall{this, "wall", &wall_, "."};
  void reset() override { v_ = speed(); }

 private:
  void onStep(const StepInfo& s) { wall_ = s.time + s.dt > touch_time() - 1e-9; }
  double v_ = 0;
  bool wall_ = false;
};

EpisodeResult run(double speed, double touch_time) {
  NodeRegistry reg;
  registerAllNodes(reg);
  reg.add<TestApproach>();
  const std::string text = R"({"skygraph": 1, "nodes": [
    {"id": "loop", "type": "EpisodeLoop", "params": {"dt": 0.1}},
    {"id": "robot", "type": "TestApproach", "params": {"speed": )" +
                           std::to_string(speed) + R"(, "touch_time": )" +
                           std::to_string(touch_time) + R"(}},
    {"id": "task", "type": "BioloidTask"}],
  "links": [
    {"from": "loop.episode_start", "to": "task.episode_start"},
    {"from": "loop.control_step", "to": "robot.control_step"},
    {"from": "loop.control_step", "to": "task.control_step"},
    {"from": "robot.v_ir", "to": "task.v_ir"},
    {"from": "robot.wall", "to": "task.wall_contact"},
    {"from": "task.reward", "to": "loop.reward"},
    {"from": "task.end", "to": "loop.end_episode"}]})";
  LoadResult r = loadGraphText(text, "task.json", ".", reg);
  EXPECT_TRUE(r.ok()) << formatProblems(r.problems);
  r.graph->resetAll();
  return static_cast<EpisodeLoop*>(r.graph->find("loop"))->runEpisode(0);
}

// Eq. 2.22 summed over the cycles: the return is (v_IR - 0.15) times the episode's length.
TEST(BioloidTask, PaysVirMinusTheTimePenaltyAndEndsAfterFiftySeconds) {
  const EpisodeResult e = run(0.05, 1e9);
  EXPECT_EQ(e.end_reason, "max_time");
  EXPECT_EQ(e.steps, 500);
  EXPECT_NEAR(e.total_return, (0.05 - 0.15) * 50, 1e-9);
}

TEST(BioloidTask, EndsWhenTheRobotTouchesTheWall) {
  const EpisodeResult e = run(0.2, 3.0);
  EXPECT_EQ(e.end_reason, "wall");
  EXPECT_EQ(e.steps, 30);
  EXPECT_NEAR(e.total_return, (0.2 - 0.15) * 3.0, 1e-9);
}

}  // namespace
}  // namespace skygraph
