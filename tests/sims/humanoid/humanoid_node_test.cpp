#include "sims/humanoid/humanoid_node.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/file/graph_file.h"
#include "engine/run/episode_loop.h"
#include "tests/support/test_registry.h"

namespace skygraph {
namespace {

// A constant command, for driving the robot in tests.
class ConstantCommand final : public Module {
 public:
  static NodeInfo info() { return {"TestConstantCommand", "test", "A constant 17-vector."}; }
  Param<double> value{this, "value", 0.0, "Each element."};
  OutPort<Eigen::VectorXd> out{this, "out", &v_, "."};
  void reset() override { v_ = Eigen::VectorXd::Constant(17, value()); }

 private:
  Eigen::VectorXd v_;
};

struct Recorder : GraphListener {
  std::vector<Json> events;
  void onGraphEvent(const Json& e) override { events.push_back(e); }
};

const char* kGraph = R"({"skygraph": 1, "nodes": [
    {"id": "loop", "type": "EpisodeLoop", "params": {"dt": 0.005, "max_time": 1.0}},
    {"id": "robot", "type": "Humanoid", "params": {"command_mode": "torque",
                                                    "torque_limit": %LIMIT%}},
    {"id": "cmd", "type": "TestConstantCommand", "params": {"value": %VALUE%}}],
  "links": [
    {"from": "loop.episode_start", "to": "robot.episode_start"},
    {"from": "loop.control_step", "to": "robot.control_step"},
    {"from": "cmd.out", "to": "robot.command"},
    {"from": "robot.end", "to": "loop.end_episode"}]})";

EpisodeResult runOnce(double torque, Recorder& rec, Eigen::VectorXd* state = nullptr) {
  NodeRegistry reg;
  registerAllNodes(reg);
  reg.add<ConstantCommand>();
  std::string text = kGraph;
  text.replace(text.find("%VALUE%"), 7, std::to_string(torque));
  // The limit only lets a huge torque through when the test forces one.
  text.replace(text.find("%LIMIT%"), 7, std::to_string(std::max(1.029, std::abs(torque))));
  LoadResult r = loadGraphText(text, "humanoid.json", ".", reg);
  EXPECT_TRUE(r.ok()) << formatProblems(r.problems);
  r.graph->addListener(&rec);
  r.graph->resetAll();
  const EpisodeResult e = static_cast<EpisodeLoop*>(r.graph->find("loop"))->runEpisode(0);
  if (state) *state = static_cast<OutPort<Eigen::VectorXd>*>(r.graph->findPort("robot.state"))->get();
  r.graph->removeListener(&rec);
  return e;
}

TEST(HumanoidNode, NoTorqueForASecondIsAQuietEpisode) {
  Recorder rec;
  Eigen::VectorXd s;
  const EpisodeResult e = runOnce(0.0, rec, &s);
  EXPECT_EQ(e.end_reason, "max_time");
  EXPECT_EQ(e.steps, 200);
  ASSERT_EQ(s.size(), 47);
  EXPECT_TRUE(s.allFinite());
  EXPECT_TRUE(rec.events.empty());
}

TEST(HumanoidNode, AnUnstableSimulationEndsTheEpisodeWithAWarningAndNoNaN) {
  // Every joint driven with a huge torque (the limit raised to let it through): links spin up
  // and pass their stops, which the node reports and ends the episode on.
  Recorder rec;
  Eigen::VectorXd s;
  const EpisodeResult e = runOnce(1e6, rec, &s);
  EXPECT_EQ(e.end_reason, "unstable");
  EXPECT_LT(e.sim_time, 1.0);
  EXPECT_TRUE(s.allFinite());
  ASSERT_FALSE(rec.events.empty());
  EXPECT_EQ(rec.events.front()["type"], "warning");
  EXPECT_EQ(rec.events.front()["module"], "robot");
}

}  // namespace
}  // namespace skygraph
