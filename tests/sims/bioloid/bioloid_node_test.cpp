#include "sims/bioloid/bioloid_node.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/file/graph_file.h"
#include "engine/run/episode_loop.h"
#include "sims/bioloid/bioloid_dof.h"
#include "tests/support/test_registry.h"

namespace skygraph {
namespace {

std::string robotGraph(const std::string& robot_params, const std::string& dof_params = "{}") {
  return R"({"skygraph": 1, "nodes": [
    {"id": "loop", "type": "EpisodeLoop", "params": {"dt": 0.1, "max_time": 0.5}},
    {"id": "robot", "type": "Bioloid", "params": )" +
         robot_params + R"(},
    {"id": "dof", "type": "BioloidDoF", "params": )" +
         dof_params + R"(}],
  "links": [
    {"from": "loop.episode_start", "to": "robot.episode_start"},
    {"from": "loop.control_step", "to": "robot.control_step"},
    {"from": "robot.joint_angles", "to": "dof.whole_angles"},
    {"from": "robot.end", "to": "loop.end_episode"}]})";
}

std::string loadProblems(const std::string& text) {
  const LoadResult r = loadGraphText(text, "bioloid.json", ".", test::registry());
  return r.ok() ? "" : formatProblems(r.problems);
}

TEST(BioloidNode, RunsInSimulationAndPublishesItsSensors) {
  LoadResult r = loadGraphText(robotGraph(R"({"connection": "simulation", "wall_distance": 0.6})"),
                               "bioloid.json", ".", test::registry());
  ASSERT_TRUE(r.ok()) << formatProblems(r.problems);
  r.graph->resetAll();
  const EpisodeResult e = static_cast<EpisodeLoop*>(r.graph->find("loop"))->runEpisode(0);
  EXPECT_EQ(e.end_reason, "max_time");
  EXPECT_EQ(e.steps, 5);
  const auto* q = static_cast<OutPort<Eigen::VectorXd>*>(r.graph->findPort("robot.joint_angles"));
  ASSERT_EQ(q->get().size(), 18);
  EXPECT_NEAR(q->get()[0], -M_PI / 9, 0.02);
  EXPECT_NEAR(q->get()[1], M_PI / 9, 0.02);
  const auto* d = static_cast<OutPort<double>*>(r.graph->findPort("robot.distance"));
  EXPECT_NEAR(d->get(), 60.0, 0.5);  // standing still 0.6 m from the wall, in centimetres
  const auto* v = static_cast<OutPort<double>*>(r.graph->findPort("robot.v_ir"));
  EXPECT_NEAR(v->get(), 0.0, 0.5);
  const auto* qn = static_cast<OutPort<Eigen::VectorXd>*>(r.graph->findPort("dof.joint_angles"));
  ASSERT_EQ(qn->get().size(), 5);
  EXPECT_NEAR(qn->get()[0], q->get()[0], 1e-12);   // q1 represents {q1, q2}
  EXPECT_NEAR(qn->get()[4], q->get()[14], 1e-12);  // q15 represents {q15, q16}
}

TEST(BioloidNode, RefusesAConnectionItDoesNotHaveNamingNodeAndParameter) {
  std::string p = loadProblems(robotGraph(R"({"connection": "usb0"})"));
  EXPECT_NE(p.find("robot"), std::string::npos) << p;
  EXPECT_NE(p.find("connection"), std::string::npos) << p;
  EXPECT_NE(p.find("simulation"), std::string::npos) << p;
  // The servo bus needs its port (tests/drivers/bioloid_bus_test.cpp runs it on the simulator).
  p = loadProblems(robotGraph(R"({"connection": "port"})"));
  EXPECT_NE(p.find("'port'"), std::string::npos) << p;
  EXPECT_NE(p.find("is empty"), std::string::npos) << p;
}

TEST(BioloidNode, RefusesBadStartAnglesAndRanges) {
  std::string p = loadProblems(robotGraph(R"({"start_angles": [0, 0, 0]})"));
  EXPECT_NE(p.find("start_angles"), std::string::npos) << p;
  EXPECT_NE(p.find("18"), std::string::npos) << p;
  // q1 = 0 is outside [-45, -20] degrees.
  p = loadProblems(
      robotGraph(R"({"start_angles": [0, 0.35, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]})"));
  EXPECT_NE(p.find("q1 "), std::string::npos) << p;
  p = loadProblems(robotGraph(R"({"wall_distance": 2.0, "ir_range": 1.5})"));
  EXPECT_NE(p.find("ir_range"), std::string::npos) << p;
  p = loadProblems(robotGraph("{}", R"({"dof": 7})"));
  EXPECT_NE(p.find("dof"), std::string::npos) << p;
  EXPECT_NE(p.find("5"), std::string::npos) << p;
}

// SkyAI's coupling (ks1.agent): each group's left joints +u, its right joints -u, q13, q14, q17,
// q18 held at 0.
TEST(BioloidDoF, FiveDofCouplingIsSkyAIs) {
  const Eigen::MatrixXd C = BioloidDoFNode::fiveDofCoupling();
  ASSERT_EQ(C.rows(), 18);
  ASSERT_EQ(C.cols(), 5);
  const int group_of[18] = {0, 0, 1, 1, 1, 1, 2, 2, 3, 3, 3, 3, -1, -1, 4, 4, -1, -1};
  for (int j = 0; j < 18; ++j)
    for (int g = 0; g < 5; ++g)
      EXPECT_EQ(C(j, g), g == group_of[j] ? (j % 2 == 0 ? 1.0 : -1.0) : 0.0) << j << " " << g;
}

}  // namespace
}  // namespace skygraph
