#include "sims/humanoid/humanoid_task.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/graph.h"
#include "sims/humanoid/humanoid_model.h"
#include "tests/support/test_registry.h"

namespace skygraph {
namespace {

// Plays the robot and the action node around the task: a whole-body state it moves by hand.
class TaskDriver final : public Module {
 public:
  static NodeInfo info() { return {"TestTaskDriver", "test", "Drives a HumanoidTask."}; }
  Eigen::VectorXd x_ = Eigen::VectorXd::Zero(humanoid::kStateDim);
  Eigen::VectorXd u_ = Eigen::VectorXd::Zero(3);
  bool body_ = false, head_ = false;
  OutPort<Eigen::VectorXd> state{this, "state", &x_, "."};
  OutPort<Eigen::VectorXd> command{this, "command", &u_, "."};
  OutPort<bool> body{this, "body", &body_, "."};
  OutPort<bool> head{this, "head", &head_, "."};
  Signal<EpisodeInfo> start{this, "start", "."};
  Signal<StepInfo> step{this, "step", "."};
  Signal<Trigger> action_end{this, "action_end", "."};
  Signal<EpisodeEnd> sim_end{this, "sim_end", "."};
  Slot<double> reward{this, "reward", handler<&TaskDriver::onReward>, "."};
  Slot<EpisodeEnd> end{this, "end", handler<&TaskDriver::onEnd>, "."};
  std::vector<double> rewards;
  std::string ended;

 private:
  void onReward(const double& r) { rewards.push_back(r); }
  void onEnd(const EpisodeEnd& e) { ended = e.reason; }
};

struct TaskTest : ::testing::Test {
  NodeRegistry reg;
  std::unique_ptr<Graph> g;
  TaskDriver* d = nullptr;

  void make(const std::string& task) {
    registerAllNodes(reg);
    reg.add<TaskDriver>();
    g = std::make_unique<Graph>(reg, 1);
    d = static_cast<TaskDriver*>(&g->add(reg.create("TestTaskDriver"), "d"));
    auto m = reg.create("HumanoidTask");
    ASSERT_EQ(m->param("task")->set(Json(task)), std::nullopt);
    ASSERT_TRUE(m->configure().empty());
    g->add(std::move(m), "task");
    for (auto [f, t] : {std::pair{"d.state", "task.state"}, {"d.command", "task.command"},
                        {"d.body", "task.body_contact"}, {"d.head", "task.head_contact"},
                        {"d.start", "task.episode_start"}, {"d.step", "task.control_step"},
                        {"d.action_end", "task.action_end"}, {"d.sim_end", "task.sim_end"},
                        {"task.reward", "d.reward"}, {"task.end", "d.end"}})
      ASSERT_EQ(g->connect(f, t), std::nullopt) << f;
    g->resetAll();
    d->x_[3] = 1.0;  // identity quaternion
    d->start.emit({0});
  }
  // One 5 ms step in which the body moves by v dt.
  void step(const Eigen::Vector3d& v, const Eigen::Vector3d& omega = Eigen::Vector3d::Zero()) {
    const double dt = 0.005;
    d->x_.segment<3>(0) += v * dt;
    d->x_.segment<3>(7) = v;
    d->x_.segment<3>(10) = omega;
    d->step.emit({0, 0, 0.0, dt});
  }
};

TEST_F(TaskTest, CrawlingPaysFiftyTimesTheForwardDistance) {
  make("crawling");
  d->u_ << 3.0, 4.0, 0.0;  // |u| = 5
  for (int i = 0; i < 200; ++i) step({0.1, 0.3, 0.0});
  double sum = 0;
  for (double r : d->rewards) sum += r;
  // 1 s at 0.1 m/s forward: 50 * 0.1 = 5, less the step cost 2e-5 * 5 * 1 s; sideways is free.
  EXPECT_NEAR(sum, 5.0 - 1e-4, 1e-9);
  EXPECT_EQ(d->ended, "");
}

TEST_F(TaskTest, FallPenaltyIsPaidOncePerAction) {
  make("crawling");
  d->body_ = true;
  for (int i = 0; i < 5; ++i) step({0, 0, 0});
  EXPECT_DOUBLE_EQ(d->rewards.front(), -4.0);
  for (size_t i = 1; i < d->rewards.size(); ++i) EXPECT_DOUBLE_EQ(d->rewards[i], 0.0);
  d->action_end.emit();
  step({0, 0, 0});
  EXPECT_DOUBLE_EQ(d->rewards.back(), -4.0);
}

TEST_F(TaskTest, EpisodeEndsOnceTheReturnDropsBelowMinus40) {
  make("crawling");
  d->head_ = true;
  for (int a = 0; a < 11; ++a) {
    step({0, 0, 0});
    d->action_end.emit();
  }
  EXPECT_EQ(d->ended, "low_return");  // after the 11th penalty of 4
  EXPECT_EQ(d->rewards.size(), 11u);
}

TEST_F(TaskTest, EpisodeEndsAfter20Seconds) {
  make("crawling");
  for (int i = 0; i < 3999; ++i) step({0, 0, 0});
  EXPECT_EQ(d->ended, "");
  step({0, 0, 0});
  EXPECT_EQ(d->ended, "max_time");
}

TEST_F(TaskTest, TurningPaysYawRateAndChargesMovementAndHeadTouches) {
  make("turning");
  for (int i = 0; i < 200; ++i) step({0.03, 0.04, 0}, {0, 0, 1.0});
  double sum = 0;
  for (double r : d->rewards) sum += r;
  EXPECT_NEAR(sum, 2.5 * 1.0 - 0.5 * 0.05 * 1.0, 1e-9);  // eqs. 2.20, 2.21
  d->rewards.clear();
  d->head_ = true;
  step({0, 0, 0});
  EXPECT_NEAR(d->rewards.back(), -0.1, 1e-12);  // the head costs 0.1 in turning
  d->body_ = true;
  step({0, 0, 0});
  EXPECT_NEAR(d->rewards.back(), -3.9, 1e-12);  // the body raises this action's penalty to 4
}

TEST_F(TaskTest, FourDoFCrawlingPaysMovementAlongTheBodyAxis) {
  make("crawling_4dof");
  // Lying face down: the body's z axis points along world +x.
  const Eigen::Quaterniond q(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  d->x_.segment<4>(3) << q.w(), q.x(), q.y(), q.z();
  for (int i = 0; i < 200; ++i) step({0.1, 0.0, 0}, {0, 0, 0.2});
  double sum = 0;
  for (double r : d->rewards) sum += r;
  EXPECT_NEAR(sum, 50 * 0.1 - 5 * 0.2, 1e-9);  // eqs. 4.32, 4.33
}

TEST_F(TaskTest, UnstableSimulationIsPenalizedOnceAndNoNaNReachesTheLearner) {
  make("crawling");
  d->sim_end.emit({"unstable"});
  ASSERT_EQ(d->rewards.size(), 1u);
  EXPECT_EQ(d->rewards[0], -40.0);
  d->x_[0] = std::nan("");
  step({0, 0, 0});
  EXPECT_EQ(d->rewards.size(), 1u);
}

}  // namespace
}  // namespace skygraph
