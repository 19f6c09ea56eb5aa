#include "sims/humanoid/humanoid_node.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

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

// The 4-DoF start of SkyAI: lying face down in its pose, settled on the ground without a drop,
// and lying there quietly for a second with the PD servos holding the pose.
TEST(HumanoidNode, LyingStartIsSkyAIsPoseOnTheGround) {
  NodeRegistry reg;
  registerAllNodes(reg);
  for (const char* pose : {"lying", "lying_flat"}) {
    const std::string text = std::string(R"({"skygraph": 1, "nodes": [
        {"id": "loop", "type": "EpisodeLoop", "params": {"dt": 0.005, "max_time": 1.0}},
        {"id": "robot", "type": "Humanoid", "params": {"start_pose": ")") + pose + R"("}}],
      "links": [{"from": "loop.episode_start", "to": "robot.episode_start"},
                {"from": "loop.control_step", "to": "robot.control_step"},
                {"from": "robot.end", "to": "loop.end_episode"}]})";
    LoadResult r = loadGraphText(text, "lying.json", ".", reg);
    ASSERT_TRUE(r.ok()) << formatProblems(r.problems);
    r.graph->resetAll();
    auto* robot = static_cast<HumanoidNode*>(r.graph->find("robot"));
    const Eigen::VectorXd q0 = robot->model().jointAngles();
    if (std::string(pose) == "lying") {
      EXPECT_NEAR(q0[1], 2.596, 1e-9);
      EXPECT_NEAR(q0[6], 0.432, 1e-9);
      EXPECT_NEAR(q0[14], -0.647, 1e-9);
      EXPECT_NEAR(q0[10], 0.199, 1e-9);
    } else {
      EXPECT_TRUE(q0.isZero(1e-9));
    }
    // The body's front (+x standing) faces the ground: tilted 83.5 (or 90) degrees about y.
    const Eigen::VectorXd x0 = robot->model().state();
    const Eigen::Quaterniond rot(x0[3], x0[4], x0[5], x0[6]);
    const double tilt = std::string(pose) == "lying" ? 83.5 : 90.0;
    EXPECT_NEAR(-(rot * Eigen::Vector3d::UnitX()).z(), std::sin(tilt * M_PI / 180), 1e-9);
    const EpisodeResult e = static_cast<EpisodeLoop*>(r.graph->find("loop"))->runEpisode(0);
    EXPECT_EQ(e.end_reason, "max_time") << pose;
    const Eigen::VectorXd x = robot->model().state();
    EXPECT_LT(x[2], 0.08) << pose << ": the body lies low";
    EXPECT_LT((x.segment<2>(0) - x0.segment<2>(0)).norm(), 0.02) << pose << ": and stays put";
    EXPECT_LT((robot->model().jointAngles() - q0).cwiseAbs().maxCoeff(), 0.1) << pose;
  }
}

// A stepper, contact filter or state convention that does not exist is refused at load, with
// the node, the parameter and the choices named.
TEST(HumanoidNode, UnknownModelChoicesAreRefusedAtLoad) {
  NodeRegistry reg;
  registerAllNodes(reg);
  const char* text = R"({"skygraph": 1, "nodes": [
      {"id": "loop", "type": "EpisodeLoop"},
      {"id": "robot", "type": "Humanoid", "params": {"stepper": "rk4", "fall_contact": "soft"}},
      {"id": "dof", "type": "HumanoidDoF", "params": {"state_convention": "median"}}],
    "links": []})";
  const LoadResult r = loadGraphText(text, "bad.json", ".", reg);
  ASSERT_FALSE(r.ok());
  const std::string all = formatProblems(r.problems);
  for (const char* expected :
       {"bad.json:3:65: node 'robot' (Humanoid): parameter 'stepper': \"rk4\" is not one of "
        "\"exact\", \"quick\"",
        "node 'robot' (Humanoid): parameter 'fall_contact': \"soft\" is not one of \"raw\", "
        "\"filtered\"",
        "node 'dof' (HumanoidDoF): parameter 'state_convention': \"median\" is not one of "
        "\"representative\", \"mean\""})
    EXPECT_NE(all.find(expected), std::string::npos) << all;
}

}  // namespace
}  // namespace skygraph
