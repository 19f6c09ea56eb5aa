#include "nodes/rl/peng_q_lambda.h"

#include <gtest/gtest.h>

#include "tests/support/vectors.h"

#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <random>
#include <stdexcept>
#include <vector>

#include "nodes/fa/linear_q.h"
#include "nodes/fa/selection.h"
#include "nodes/fa/wire_fitting.h"
#include "nodes/rl/schedules.h"

namespace skygraph::rl {
namespace {

constexpr double kEps = 1e-12;

using test::vec;

// theta_0 = (1, 0), theta_1 = (0.5, 2): at phi0 = (0.6, 0.4) Q = (0.6, 1.1), at
// phi1 = (0.2, 0.8) Q = (0.2, 1.7), at phi2 = (1, 0) Q = (1, 0.5).
fa::LinearQ handQ() {
  fa::LinearQ q(2, 2);
  q.parameters() << 1, 0, 0.5, 2;
  return q;
}
const Eigen::VectorXd phi0 = vec({0.6, 0.4});
const Eigen::VectorXd phi1 = vec({0.2, 0.8});
const Eigen::VectorXd phi2 = vec({1.0, 0.0});

TEST(PengQLambda, OneStepQZeroByHand) {
  fa::LinearQ q = handQ();
  PengQLambda learner(q, {.gamma = 0.9, .lambda = 0.0});
  learner.startEpisode();
  // Non-greedy u = 0 at x0, R = 0.5: target = 0.5 + 0.9 * 1.7 = 2.03, e = 2.03 - 1.1 = 0.93,
  // e' = 2.03 - 0.6 = 1.43; Tr_0 = 0 so theta_0 += 0.1 * 1.43 * phi0.
  learner.update(phi0, {0}, 0.5, &phi1, 0.1);
  EXPECT_NEAR(learner.tdError(), 1.43, kEps);
  EXPECT_TRUE(q.parameters().isApprox(vec({1.0858, 0.0572, 0.5, 2.0}), kEps))
      << q.parameters().transpose();
  EXPECT_TRUE(learner.trace().isZero());  // lambda = 0
}

TEST(PengQLambda, TerminalNextValueIsZero) {
  fa::LinearQ q = handQ();
  PengQLambda learner(q, {.gamma = 0.9, .lambda = 0.0});
  // target = R = 2; e' = 2 - 1.1; theta_1 += 0.5 * 0.9 * phi0.
  learner.update(phi0, {1}, 2.0, nullptr, 0.5);
  EXPECT_NEAR(learner.tdError(), 0.9, kEps);
  EXPECT_TRUE(q.parameters().isApprox(vec({1.0, 0.0, 0.77, 2.18}), kEps));
}

TEST(PengQLambda, TwoStepsWithTraceByHand) {
  fa::LinearQ q = handQ();
  PengQLambda learner(q, {.gamma = 0.9, .lambda = 0.5, .trace = TraceKind::Accumulating});
  learner.startEpisode();
  learner.update(phi0, {0}, 0.5, &phi1, 0.1);
  // Tr_1 = gamma lambda grad Q(x0, 0) = 0.45 (0.6, 0.4, 0, 0).
  EXPECT_TRUE(learner.trace().isApprox(vec({0.27, 0.18, 0, 0}), kEps));
  // Step 2, non-greedy u = 0 at x1, R = -0.2, x2: Q(x1, 0) = 1.0858*0.2 + 0.0572*0.8 = 0.26292,
  // V(x1) = 1.7, V(x2) = 1.0858; target = -0.2 + 0.9 * 1.0858 = 0.77722,
  // e = 0.77722 - 1.7 = -0.92278, e' = 0.77722 - 0.26292 = 0.5143.
  // theta_0 = (1.0858, 0.0572) + 0.1 (-0.92278) (0.27, 0.18) + 0.1 (0.5143) (0.2, 0.8)
  //         = (1.07117094, 0.08173396); theta_1 has no trace and is not taken: unchanged.
  learner.update(phi1, {0}, -0.2, &phi2, 0.1);
  EXPECT_NEAR(learner.tdError(), 0.5143, kEps);
  EXPECT_TRUE(q.parameters().isApprox(vec({1.07117094, 0.08173396, 0.5, 2.0}), kEps))
      << q.parameters().transpose();
  // Tr_2 = 0.45 (Tr_1 + grad Q(x1, 0)) = 0.45 (0.47, 0.98, 0, 0).
  EXPECT_TRUE(learner.trace().isApprox(vec({0.2115, 0.441, 0, 0}), kEps));
}

TEST(PengQLambda, TraceKindsOnARepeatedFeature) {
  // One-hot phi visited twice, gamma lambda = 0.81. After one visit every kind gives 0.81; after
  // two, accumulating 0.81 (0.81 + 1) = 1.4661, SkyAI's clip 1, Singh-Sutton 0.81 max(0.81, 1).
  const Eigen::VectorXd phi = vec({1.0, 0.0});
  struct Case {
    TraceKind kind;
    double after_two;
  };
  for (const Case& c : {Case{TraceKind::Accumulating, 1.4661}, Case{TraceKind::Replacing, 1.0},
                        Case{TraceKind::ReplacingMax, 0.81}}) {
    fa::LinearQ q(2, 2);
    PengQLambda learner(q, {.gamma = 0.9, .lambda = 0.9, .trace = c.kind});
    learner.update(phi, {1}, 0.0, &phi, 0.1);
    EXPECT_TRUE(learner.trace().isApprox(vec({0, 0, 0.81, 0}), kEps));
    learner.update(phi, {1}, 0.0, &phi, 0.1);
    EXPECT_NEAR(learner.trace()(2), c.after_two, kEps) << static_cast<int>(c.kind);
    learner.startEpisode();
    EXPECT_TRUE(learner.trace().isZero());
  }
}

TEST(PengQLambda, ReplacingFallsBackToAccumulatingForWireFitting) {
  // Section 2.1.1: replacing traces only for a linear Q.
  auto run = [](TraceKind kind) {
    fa::WireFitting wf(2, {vec({0.0}), vec({1.0})});
    wf.theta(0) << 5, 5;
    PengQLambda learner(wf, {.gamma = 0.9, .lambda = 0.9, .trace = kind});
    const Eigen::VectorXd phi = vec({1.0, 0.0});
    for (int i = 0; i < 3; ++i) learner.update(phi, {0}, 1.0, &phi, 0.0);
    return Eigen::VectorXd(learner.trace());
  };
  const Eigen::VectorXd accumulating = run(TraceKind::Accumulating);
  EXPECT_GT(accumulating.maxCoeff(), 1.0);
  EXPECT_TRUE(run(TraceKind::Replacing).isApprox(accumulating));
  EXPECT_TRUE(run(TraceKind::ReplacingMax).isApprox(accumulating));
}

TEST(PengQLambda, AtSelectionUsesValuesFromTheChoice) {
  fa::LinearQ q = handQ();
  PengQLambda learner(q, {.gamma = 0.9, .lambda = 0.0, .timing = ValueTiming::AtSelection});
  learner.startEpisode();
  learner.chose(phi0, {0});  // Q(x0, 0) = 0.6, V(x0) = 1.1
  // An update elsewhere changes theta_0 between the choice and this action's update ...
  q.actionParameters(0) += vec({1.0, 1.0});
  // ... and, in SkyAI's order, the next action is chosen before this one is learned from.
  learner.chose(phi1, {1});
  learner.update(phi0, {0}, 0.5, &phi1, 0.1);
  // V(x1) = max(2*0.2 + 0.8, 1.7) = 1.7 is taken now; target 2.03, e' = 2.03 - 0.6 = 1.43
  // (ValueTiming::Now would use Q(x0, 0) = 1.6 and give 0.43).
  EXPECT_NEAR(learner.tdError(), 1.43, kEps);
  EXPECT_TRUE(q.parameters().isApprox(vec({2.0858, 1.0572, 0.5, 2.0}), kEps))
      << q.parameters().transpose();
  // The second waiting choice was recorded with theta as it was then: Q(x1, 1) = 1.7.
  learner.update(phi1, {1}, 0.0, nullptr, 0.1);
  EXPECT_NEAR(learner.tdError(), -1.7, kEps);
}

TEST(PengQLambda, NowIgnoresChoices) {
  fa::LinearQ q = handQ();
  PengQLambda learner(q, {.gamma = 0.9, .lambda = 0.0});
  learner.chose(phi0, {0});
  q.actionParameters(0) += vec({1.0, 1.0});
  learner.update(phi0, {0}, 0.5, &phi1, 0.1);
  EXPECT_NEAR(learner.tdError(), 0.43, kEps);
}

TEST(PengQLambda, AtSelectionMisuseThrows) {
  fa::LinearQ q = handQ();
  PengQLambda learner(q, {.timing = ValueTiming::AtSelection});
  EXPECT_THROW(learner.update(phi0, {0}, 0.0, nullptr, 0.1), std::logic_error);
  learner.chose(phi0, {0});
  EXPECT_THROW(learner.update(phi0, {1}, 0.0, nullptr, 0.1), std::logic_error);
  learner.chose(phi1, {1});
  EXPECT_THROW(learner.chose(phi2, {0}), std::logic_error);
  learner.startEpisode();
  EXPECT_THROW(learner.update(phi0, {0}, 0.0, nullptr, 0.1), std::logic_error);
}

TEST(PengQLambda, RejectsBadConfig) {
  fa::LinearQ q(2, 2);
  EXPECT_THROW(PengQLambda(q, {.gamma = 1.5}), std::invalid_argument);
  EXPECT_THROW(PengQLambda(q, {.lambda = -0.1}), std::invalid_argument);
  EXPECT_THROW(PengQLambda(q, {.trace_max = 0.0}), std::invalid_argument);
}

TEST(PengQLambda, UpdateAppliesTheWireConstraint) {
  fa::WireFitting wf(1, {vec({0.0}), vec({1.0})});
  int calls = 0;
  wf.setConstraint([&calls](int wire, Eigen::Ref<Eigen::VectorXd> u_i) {
    ++calls;
    u_i(0) = std::clamp(u_i(0), wire - 0.1, wire + 0.1);
  });
  wf.theta(0)(0) = 1.0;
  PengQLambda learner(wf, {.gamma = 0.9, .lambda = 0.9});
  const Eigen::VectorXd phi = vec({1.0});
  // A large reward for the action halfway between pulls the higher wire (q_0 = 1) towards it
  // and pushes the lower one (q_1 = 0) away, each by about 100, far out of its region.
  const Eigen::VectorXd u = vec({0.5});
  learner.update(phi, {-1, &u}, 100.0, &phi, 1.0);
  EXPECT_EQ(calls, 2);
  EXPECT_NEAR(wf.controlVector(0)(0), 0.1, kEps);
  EXPECT_NEAR(wf.controlVector(1)(0), 1.1, kEps);
}

// A deterministic chain 0 -> 1 -> 2 -> terminal. Action 1 (right) moves on, paying 1 when it
// leaves state 2; action 0 (left) moves back (state 0 stays) and pays 0. With gamma = 0.9:
// V* = (0.81, 0.9, 1); Q*(s, left) = 0.9 V*(max(s-1, 0)) = (0.729, 0.729, 0.81).
struct Chain {
  static constexpr int kStates = 3;
  static Eigen::VectorXd oneHot(int s) { return Eigen::VectorXd::Unit(kStates, s); }
  // Returns the next state, or -1 when terminal.
  static int step(int s, int a, double& reward) {
    reward = (s == 2 && a == 1) ? 1.0 : 0.0;
    if (a == 1) return s == 2 ? -1 : s + 1;
    return std::max(s - 1, 0);
  }
};

const Eigen::Matrix<double, 3, 2> kChainQ =
    (Eigen::Matrix<double, 3, 2>() << 0.729, 0.81, 0.729, 0.9, 0.81, 1.0).finished();

double chainQ(const fa::LinearQ& q, int s, int a) {
  return q.value(Chain::oneHot(s), {a});
}

// Runs episodes from random starts, choosing each next action before learning from the last
// one (SkyAI's order), so that both value timings are exercised.
void runChain(fa::LinearQ& q, PengQLambda& learner, int episodes, double tau0, double delta_tau,
              double alpha, unsigned seed) {
  std::mt19937 rng(seed);
  auto uniform = [&rng] { return std::uniform_real_distribution<double>(0.0, 1.0)(rng); };
  Eigen::VectorXd values(2);
  for (int episode = 0; episode < episodes; ++episode) {
    const double tau = temperature(tau0, delta_tau, episode);
    learner.startEpisode();
    int s = static_cast<int>(uniform() * Chain::kStates);
    Eigen::VectorXd phi = Chain::oneHot(s);
    q.choiceValues(phi, values);
    int a = fa::boltzmannSelect(values, tau, uniform);
    learner.chose(phi, {a});
    for (int t = 0; t < 200; ++t) {
      double reward = 0;
      const int next = Chain::step(s, a, reward);
      if (next < 0) {
        learner.update(phi, {a}, reward, nullptr, alpha);
        break;
      }
      const Eigen::VectorXd phi_next = Chain::oneHot(next);
      q.choiceValues(phi_next, values);
      const int a_next = fa::boltzmannSelect(values, tau, uniform);
      learner.chose(phi_next, {a_next});
      learner.update(phi, {a}, reward, &phi_next, alpha);
      s = next;
      a = a_next;
      phi = phi_next;
    }
  }
}

TEST(PengQLambda, QZeroConvergesToQStarUnderRandomActions) {
  for (ValueTiming timing : {ValueTiming::Now, ValueTiming::AtSelection}) {
    fa::LinearQ q(Chain::kStates, 2);
    PengQLambda learner(q, {.gamma = 0.9, .lambda = 0.0, .timing = timing});
    // tau = inf: uniformly random actions, off-policy; Q(0) is Watkins' Q-learning here.
    runChain(q, learner, 3000, std::numeric_limits<double>::infinity(), 0.0, 0.1, 1);
    for (int s = 0; s < 3; ++s)
      for (int a = 0; a < 2; ++a)
        EXPECT_NEAR(chainQ(q, s, a), kChainQ(s, a), 1e-6) << "s " << s << " a " << a;
  }
}

TEST(PengQLambda, QLambdaConvergesOnTheGreedyPath) {
  // With lambda > 0 Peng's Q(lambda) learns Q* only as exploration vanishes (the traces carry
  // exploratory rewards), so tau decays to greedy and the greedy path is checked.
  for (ValueTiming timing : {ValueTiming::Now, ValueTiming::AtSelection}) {
    for (TraceKind kind :
         {TraceKind::Replacing, TraceKind::ReplacingMax, TraceKind::Accumulating}) {
      fa::LinearQ q(Chain::kStates, 2);
      PengQLambda learner(q, {.gamma = 0.9, .lambda = 0.9, .trace = kind, .timing = timing});
      runChain(q, learner, 3000, 1.0, 0.01, 0.1, 2);
      for (int s = 0; s < 3; ++s) {
        EXPECT_NEAR(chainQ(q, s, 1), kChainQ(s, 1), 1e-6)
            << "s " << s << " kind " << static_cast<int>(kind);
        EXPECT_LT(chainQ(q, s, 0), chainQ(q, s, 1));
      }
    }
  }
}

TEST(PengQLambda, SingleActionIsTdLambda) {
  // One action: Q = V and Peng's Q(lambda) is TD(lambda). Rewards 0.1, -0.2, 1 along the chain:
  // V = (0.1 + 0.9 * 0.7, -0.2 + 0.9 * 1, 1) = (0.73, 0.7, 1).
  fa::LinearQ q(3, 1);
  PengQLambda learner(q, {.gamma = 0.9, .lambda = 0.9});
  const double rewards[] = {0.1, -0.2, 1.0};
  for (int episode = 0; episode < 500; ++episode) {
    learner.startEpisode();
    for (int s = 0; s < 3; ++s) {
      const Eigen::VectorXd phi = Chain::oneHot(s);
      const Eigen::VectorXd phi_next = Chain::oneHot(std::min(s + 1, 2));
      learner.update(phi, {0}, rewards[s], s == 2 ? nullptr : &phi_next, 0.2);
    }
  }
  EXPECT_TRUE(q.parameters().isApprox(vec({0.73, 0.7, 1.0}), 1e-9)) << q.parameters().transpose();
}

TEST(Schedules, ExponentialDecayWithFloor) {
  EXPECT_NEAR(stepSize(0.3, 0.002, 0), 0.3, kEps);
  EXPECT_NEAR(stepSize(0.3, 0.002, 500), 0.3 * std::exp(-1.0), kEps);
  // Chapter 6: alpha = max(0.05, 0.3 exp(-0.002 N)).
  EXPECT_NEAR(stepSize(0.3, 0.002, 2000, 0.05), 0.05, kEps);
  EXPECT_NEAR(temperature(0.1, 0.005, 200), 0.1 * std::exp(-1.0), kEps);
  EXPECT_NEAR(temperature(5.0, 0.004, 0, 0.5), 5.0, kEps);
}


}  // namespace
}  // namespace skygraph::rl
