// MG prioritized sweeping (algorithm 3, lines 15-24; eqs. 5.3-5.4) on a 3-feature, 2-action
// example computed by hand (tests/nodes/model/hand_values.py), and algorithm 3's Q(0) as the
// QLambda learner with lambda 0.
#include <gtest/gtest.h>

#include "nodes/rl/mg_sweeping.h"
#include "nodes/rl/peng_q_lambda.h"

namespace skygraph {
namespace {

struct Example {
  model::SimpleDynamics dynamics{3, 2, true};
  model::RewardModel reward{3, 2};
  fa::LinearQ q{3, 2};

  Example() {
    Eigen::MatrixXd f0(3, 3), f1(3, 3);
    f0 << 0.1, 0.5, 0.0,  //
        0.6, 0.2, 0.4,    //
        0.3, 0.3, 0.6;
    f1 << 0.2, 0.35, 0.9,  //
        0.7, 0.1, 0.05,    //
        0.1, 0.55, 0.05;
    dynamics.load({{"F", {toJson(f0), toJson(f1)}}});
    Eigen::MatrixXd b(3, 2);
    b << 0.05, 0.0,  //
        0.0, -0.1,   //
        1.0, 0.2;
    reward.load({{"b", toJson(b)}});
    q.actionParameters(0) = Eigen::Vector3d(0.1, -0.2, 0.3);
    q.actionParameters(1) = Eigen::Vector3d(0.0, 0.4, -0.1);
  }
};

rl::MGConfig config() {
  rl::MGConfig c;
  c.gamma = 0.9;
  c.alpha = 0.1;
  c.n_pln = 2;
  c.th1 = 0.2;
  c.th2 = 0.3;
  return c;
}

TEST(MGSweeping, PredecessorsFollowEqs5_3And5_4) {
  Example e;
  rl::MGPlanner p(e.q, e.dynamics, e.reward, config());
  std::vector<std::pair<Eigen::Index, int>> pred;
  using P = std::vector<std::pair<Eigen::Index, int>>;
  p.predecessors(0, pred);
  EXPECT_EQ(pred, (P{{1, 0}, {2, 1}})) << "j = 2 by action 1: F_1[0,2] = 0.9 beats F_0's 0";
  p.predecessors(1, pred);
  EXPECT_EQ(pred, (P{{0, 1}, {2, 0}}));
  p.predecessors(2, pred);
  EXPECT_EQ(pred, (P{{1, 1}})) << "j = 0: the best, F_0[2,0] = 0.3, is not above Th_2 = 0.3";
}

TEST(MGSweeping, OneSweepOfTwoPopsMatchesTheHandComputation) {
  Example e;
  rl::MGPlanner p(e.q, e.dynamics, e.reward, config());
  // Only phi[1] = 0.7 is above Th_1 (0.2 is not): feature 1 waits with |0.5 * 0.7|.
  p.enqueue(Eigen::Vector3d(0.1, 0.7, 0.2), 0.5);
  ASSERT_EQ(p.queue().size(), 1);
  EXPECT_EQ(p.queue().priorities()[1], 0.35);
  EXPECT_EQ(p.plan(), 2);
  // Pop 1: theta_1[0] += 0.1 * 0.243, theta_0[2] += 0.1 * 0.79; pop 2 (priority 0.316):
  // theta_1[1] += 0.1 * -0.298895.
  EXPECT_NEAR(e.q.actionParameters(0)[0], 0.1, 1e-15);
  EXPECT_NEAR(e.q.actionParameters(0)[1], -0.2, 1e-15);
  EXPECT_NEAR(e.q.actionParameters(0)[2], 0.379, 1e-15);
  EXPECT_NEAR(e.q.actionParameters(1)[0], 0.0243, 1e-15);
  EXPECT_NEAR(e.q.actionParameters(1)[1], 0.3701105, 1e-15);
  EXPECT_NEAR(e.q.actionParameters(1)[2], -0.1, 1e-15);
  EXPECT_EQ(p.updates(), 3);
  EXPECT_EQ(p.queue().size(), 2);
  EXPECT_NEAR(p.queue().priorities()[0], 0.1701, 1e-15);
  EXPECT_NEAR(p.queue().priorities()[1], 0.16439225, 1e-15);
  EXPECT_LT(p.queue().priorities()[2], 0) << "feature 2 was popped and not put back";
}

TEST(MGSweeping, ZeroPlanningDepthPlansNothing) {
  Example e;
  rl::MGConfig c = config();
  c.n_pln = 0;
  rl::MGPlanner p(e.q, e.dynamics, e.reward, c);
  const Eigen::VectorXd before = e.q.parameters();
  p.enqueue(Eigen::Vector3d(0.1, 0.7, 0.2), 0.5);
  EXPECT_EQ(p.plan(), 0);
  EXPECT_EQ(e.q.parameters(), before);
}

TEST(MGSweeping, ThresholdsOutsideTheirRangesAreRefused) {
  Example e;
  for (auto change : {+[](rl::MGConfig& c) { c.th1 = 1.5; }, +[](rl::MGConfig& c) { c.th2 = -0.1; },
                      +[](rl::MGConfig& c) { c.n_pln = -1; }}) {
    rl::MGConfig c = config();
    change(c);
    EXPECT_THROW(rl::MGPlanner(e.q, e.dynamics, e.reward, c), std::invalid_argument);
  }
  model::SimpleDynamics other(4, 2, true);
  EXPECT_THROW(rl::MGPlanner(e.q, other, e.reward, config()), std::invalid_argument);
}

TEST(FeatureQueue, PuttingAgainKeepsTheHigherPriority) {
  rl::FeatureQueue q;
  q.resize(4);
  q.put(2, 0.5);
  q.put(2, 0.2);
  q.put(0, 0.3);
  q.put(3, 0.3);
  EXPECT_EQ(q.size(), 3);
  EXPECT_EQ(q.pop(), 2);
  EXPECT_EQ(q.pop(), 0) << "equal priorities: the lower index first";
  q.put(0, 0.1);
  EXPECT_EQ(q.pop(), 3);
  EXPECT_EQ(q.pop(), 0);
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.pop(), -1);
}

// Algorithm 3, lines 10-11, is Peng's Q(lambda) with lambda = 0: two updates in a row (the
// second would feel a trace if one were left).
TEST(DynaMG, QZeroIsPengsQLambdaWithLambdaZero) {
  fa::LinearQ q(3, 2), hand(3, 2);
  rl::PengQLambdaConfig c;
  c.gamma = 0.9;
  c.lambda = 0.0;
  rl::PengQLambda learner(q, c);
  learner.startEpisode();
  const Eigen::Vector3d phi0(0.2, 0.5, 0.3), phi1(0.1, 0.1, 0.8), phi2(0.6, 0.3, 0.1);
  struct Step {
    const Eigen::Vector3d* phi;
    int a;
    double r;
    const Eigen::Vector3d* next;
  };
  for (const Step& s : {Step{&phi0, 1, 0.5, &phi1}, Step{&phi1, 0, -0.25, &phi2},
                        Step{&phi2, 1, 1.0, &phi0}}) {
    const Eigen::VectorXd phi = *s.phi, next = *s.next;
    learner.update(phi, {s.a, nullptr}, s.r, &next, 0.1);
    const double target =
        s.r + 0.9 * std::max(hand.actionParameters(0).dot(next), hand.actionParameters(1).dot(next));
    const double delta = target - hand.actionParameters(s.a).dot(phi);
    hand.actionParameters(s.a) += 0.1 * delta * phi;
    EXPECT_NEAR(learner.tdError(), delta, 1e-15);
  }
  for (Eigen::Index i = 0; i < q.parameters().size(); ++i)
    EXPECT_NEAR(q.parameters()[i], hand.parameters()[i], 1e-15) << "theta element " << i;
}

}  // namespace
}  // namespace skygraph
