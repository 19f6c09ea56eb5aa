// The HumanoidDoF node between a whole-body state and a learner, on a coupling worked by hand:
// reduced joint 0 drives joints 2 (+1) and 5 (-1), a mirrored pair; reduced joint 1 drives
// joint 9 alone. The whole state's value i is i / 100, so every output names where it came from.
#include "sims/humanoid/dof_node.h"

#include <gtest/gtest.h>

#include "engine/core/graph.h"
#include "nodes/register_all.h"
#include "sims/humanoid/dof_config.h"
#include "sims/humanoid/humanoid_model.h"
#include "tests/support/vectors.h"

namespace skygraph {
namespace {

class WholeBody final : public Module {
 public:
  static NodeInfo info() { return {"TestWholeBody", "test", "A fixed state and command."}; }
  OutPort<Eigen::VectorXd> whole{this, "whole", &w, "."};
  OutPort<Eigen::VectorXd> u{this, "u", &cmd, "."};
  Eigen::VectorXd w, cmd;
};

struct DoFNodeTest : ::testing::Test {
  NodeRegistry reg;
  std::unique_ptr<Graph> g;
  WholeBody* body = nullptr;
  HumanoidDoFNode* dof = nullptr;

  void build(const std::string& convention) {
    registerAllNodes(reg);
    reg.add<WholeBody>();
    g = std::make_unique<Graph>(reg, 1);
    body = static_cast<WholeBody*>(&g->add(reg.create("TestWholeBody"), "body"));
    dof = static_cast<HumanoidDoFNode*>(&g->add(reg.create("HumanoidDoF"), "dof"));
    Json c = Json::array();
    for (int j = 0; j < humanoid::kJointCount; ++j)
      c.push_back({j == 2 ? 1.0 : j == 5 ? -1.0 : 0.0, j == 9 ? 1.0 : 0.0});
    ASSERT_EQ(dof->coupling.set(c), std::nullopt);
    ASSERT_EQ(dof->state_convention.set(Json(convention)), std::nullopt);
    ASSERT_EQ(g->connect("body.whole", "dof.whole_state"), std::nullopt);
    ASSERT_EQ(g->connect("body.u", "dof.command"), std::nullopt);
    body->w =
        Eigen::VectorXd::LinSpaced(humanoid::kStateDim, 0.0, (humanoid::kStateDim - 1) / 100.0);
    body->cmd = test::vec({0.4, -0.3});
    ASSERT_TRUE(dof->configure().empty());
    g->resetAll();
  }
  Eigen::VectorXd out(const char* port) {
    return static_cast<OutPort<Eigen::VectorXd>*>(g->findPort(std::string("dof.") + port))->get();
  }
};

TEST_F(DoFNodeTest, TheCommandIsExpandedToTheCoupledJointsWithTheirSigns) {
  build("representative");
  EXPECT_EQ(static_cast<OutPort<int>*>(g->findPort("dof.size"))->get(), 2);
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(humanoid::kJointCount);
  expected(2) = 0.4;
  expected(5) = -0.4;
  expected(9) = -0.3;
  EXPECT_EQ(out("whole_command"), expected);
}

// Eq. 6.20's x = (c_0z, quaternion, q_ND, velocity, angular velocity, dq_ND): with the
// representative joints 2 and 9, q_ND = (q_2, q_9) = values 15 and 22, dq_ND = values 32 and 39.
TEST_F(DoFNodeTest, TheRepresentativeStateIsEq620) {
  build("representative");
  EXPECT_TRUE(out("state").isApprox(test::vec({0.02, 0.03, 0.04, 0.05, 0.06, 0.15, 0.22, 0.07, 0.08,
                                               0.09, 0.10, 0.11, 0.12, 0.32, 0.39}),
                                    1e-15))
      << out("state").transpose();
  EXPECT_TRUE(out("joint_angles").isApprox(test::vec({0.15, 0.22}), 1e-15));
  EXPECT_TRUE(out("joint_velocities").isApprox(test::vec({0.32, 0.39}), 1e-15));
}

// The mean over the mirrored pair, each joint times its sign: (q_2 - q_5) / 2 = (0.15 - 0.18) / 2.
TEST_F(DoFNodeTest, TheMeanConventionAveragesTheGroupWithItsSigns) {
  build("mean");
  EXPECT_NEAR(out("joint_angles")(0), -0.015, 1e-15);
  EXPECT_NEAR(out("joint_angles")(1), 0.22, 1e-15);
  EXPECT_NEAR(out("joint_velocities")(0), -0.015, 1e-15);
  EXPECT_NEAR(out("state")(5), -0.015, 1e-15);
  EXPECT_NEAR(out("state")(13), -0.015, 1e-15);
}

}  // namespace
}  // namespace skygraph
