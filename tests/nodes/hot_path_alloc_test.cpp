// The per-step and per-action paths allocate nothing: malloc is counted while they run
// (tests/support/malloc_counter.h).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "nodes/action/bftrans.h"
#include "nodes/bf/ngnet.h"
#include "nodes/fa/linear_q.h"
#include "nodes/fa/wire_fitting.h"
#include "nodes/model/feature_dynamics.h"
#include "nodes/model/reward_model.h"
#include "nodes/rl/mg_sweeping.h"
#include "nodes/rl/peng_q_lambda.h"
#include "sims/maze2d/maze2d_world.h"
#include "tests/support/malloc_counter.h"

namespace skygraph {
namespace {

using test::mallocsDuring;

TEST(HotPath, CounterSeesAnAllocation) {
  EXPECT_GE(mallocsDuring([] {
              Eigen::VectorXd v(1000);
              v.setZero();
              EXPECT_EQ(v.sum(), 0.0);
            }),
            1);
}

TEST(HotPath, Maze2dStepAndFeaturesAllocateNothing) {
  maze2d::World world(maze2d::shippedLayout(0));
  const bf::NGnet net(bf::gridAllocation(bf::maze2dGrid()));
  Eigen::VectorXd x(2), phi(net.size());
  world.reset();
  const long n = mallocsDuring([&] {
    for (int s = 0; s < 1000; ++s) {
      world.step(Eigen::Vector2d(0.02, 0.01));
      x = world.x();
      net.features(x, phi);
    }
  });
  EXPECT_EQ(n, 0);
}

TEST(HotPath, LinearQLambdaUpdateAllocatesNothing) {
  fa::LinearQ q(64, 64);
  rl::PengQLambda learner(q);
  Eigen::VectorXd phi = Eigen::VectorXd::Constant(64, 1.0 / 64), next = phi, values(64);
  next[3] += 0.1;
  learner.startEpisode();
  const long n = mallocsDuring([&] {
    for (int k = 0; k < 100; ++k) {
      q.choiceValues(phi, values);
      learner.chose(phi, {k % 64});
      learner.update(phi, {k % 64}, 0.5, &next, 0.3);
    }
  });
  EXPECT_EQ(n, 0);
}

TEST(HotPath, WireFittingUpdateAllocatesNothing) {
  std::vector<Eigen::VectorXd> wires;
  for (int i = 0; i < 16; ++i) wires.push_back(Eigen::Vector2d(std::cos(i), std::sin(i)));
  fa::WireFitting wf(64, wires);
  rl::PengQLambda learner(wf);
  Eigen::VectorXd phi = Eigen::VectorXd::Constant(64, 1.0 / 64), values(16);
  const Eigen::VectorXd u = wires[2];
  learner.startEpisode();
  const long n = mallocsDuring([&] {
    for (int k = 0; k < 100; ++k) {
      wf.choiceValues(phi, values);
      learner.chose(phi, {2, &u});
      learner.update(phi, {2, &u}, 0.5, &phi, 0.3);
    }
  });
  EXPECT_EQ(n, 0);
}

TEST(HotPath, BFTransActionAllocatesNothing) {
  const auto bfs = bf::gridAllocation(bf::maze2dGrid());
  action::BFTrans bt(bfs, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(2, 2));
  const bf::NGnet net(bfs);
  Eigen::VectorXd x = Eigen::Vector2d(-0.8, 0.1), phi(64), q_d(2);
  net.features(x, phi);
  const long n = mallocsDuring([&] {
    for (Eigen::Index k = 0; k < 64; ++k) {
      bt.start(x, phi, 0.3, bt.q_center(k));
      for (double t = 0; !bt.finished(t); t += 0.01) bt.reference(t + 0.01, q_d);
    }
  });
  EXPECT_EQ(n, 0);
}

// Dyna-MG's step (algorithm 3, lines 12-24) on the maze's 64 BFs: the model updates, the lazy F_a
// extraction and the sweeping.
TEST(HotPath, DynaMGStepAllocatesNothing) {
  const bf::NGnet net(bf::gridAllocation(bf::maze2dGrid()));
  for (bool mixfs : {true, false}) {
    std::unique_ptr<model::FeatureDynamics> m;
    if (mixfs)
      m = std::make_unique<model::MixFSDynamics>(net, 4, true);
    else
      m = std::make_unique<model::SimpleDynamics>(64, 4, true);
    model::RewardModel r(64, 4);
    fa::LinearQ q(64, 4);
    rl::MGPlanner planner(q, *m, r, rl::MGConfig{});
    Eigen::VectorXd x(2), x2(2), phi(64), phi2(64);
    // Four points visited in a cycle, action k % 4 always from point k % 4, so that F_a grows
    // past Th_2 and the sweeps find predecessors; the warm-up sizes everything.
    auto step = [&](int k) {
      x = Eigen::Vector2d(-0.8 + 0.3 * (k % 4), 0.1);
      x2 = Eigen::Vector2d(-0.8 + 0.3 * ((k + 1) % 4), 0.1);
      net.features(x, phi);
      net.features(x2, phi2);
      m->update(x, phi, k % 4, x2, phi2, 0.1);
      r.update(phi, k % 4, -0.01, 0.1);
      planner.enqueue(phi, 0.3);
      planner.plan();
    };
    for (int k = 0; k < 50; ++k) step(k);
    const long n = mallocsDuring([&] {
      for (int k = 0; k < 200; ++k) step(k);
    });
    EXPECT_EQ(n, 0) << (mixfs ? "MixFS" : "Simple");
    EXPECT_GT(planner.updates(), 0) << "the sweeps must have planned"
                                     << (mixfs ? " (MixFS)" : " (Simple)");
  }
}

}  // namespace
}  // namespace skygraph
