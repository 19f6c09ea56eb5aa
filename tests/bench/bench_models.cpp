// Dyna-MG (MixFS) on the 64-BF windless easy maze (section 5.5.2), timed per learner step (one
// action of 0.1 s = 10 control steps): the Q(0) update, the model updates (algorithm 4 and line
// 14), the lazy extraction of F_a (eq. 5.6, at most once per model change: counted), and MG
// prioritized sweeping with N_pln 5. Heap allocations in the loop are counted after a warm-up.
//   bench_models [--episodes N] [--model mixfs|simple]
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <string>

#include "nodes/bf/ngnet.h"
#include "nodes/fa/linear_q.h"
#include "nodes/fa/selection.h"
#include "nodes/model/feature_dynamics.h"
#include "nodes/model/reward_model.h"
#include "nodes/action/radial_actions.h"
#include "nodes/rl/mg_sweeping.h"
#include "nodes/rl/peng_q_lambda.h"
#include "sims/maze2d/maze2d_world.h"
#include "tests/support/malloc_counter.h"

int main(int argc, char** argv) {
  using namespace skygraph;
  using Clock = std::chrono::steady_clock;
  using test::g_counting_mallocs;
  using test::g_mallocs;
  long episodes = 300;
  std::string kind = "mixfs";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--episodes") && i + 1 < argc) {
      episodes = std::max(1L, std::atol(argv[++i]));
    } else if (!std::strcmp(argv[i], "--model") && i + 1 < argc) {
      kind = argv[++i];
    } else {
      std::fprintf(stderr, "usage: bench_models [--episodes N] [--model mixfs|simple]\n");
      return 2;
    }
  }
  if (kind != "mixfs" && kind != "simple") {
    std::fprintf(stderr, "bench_models: --model is mixfs or simple, not '%s'\n", kind.c_str());
    return 2;
  }
  std::mt19937_64 gen(1);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const bf::NGnet net(bf::gridAllocation(bf::maze2dGrid(), bf::maze2dGridNoise(),
                                         [&] { return u01(gen); }));
  maze2d::WorldOptions wo;
  wo.windless = true;
  maze2d::World world(maze2d::shippedLayout(3), wo);
  const action::RadialActions moves(4);
  const int actions = 4, steps_per_action = 10;
  fa::LinearQ q(net.size(), actions);
  rl::PengQLambdaConfig qc;
  qc.gamma = 0.9;
  qc.lambda = 0.0;
  rl::PengQLambda learner(q, qc);
  std::unique_ptr<model::FeatureDynamics> dynamics;
  if (kind == "mixfs")
    dynamics = std::make_unique<model::MixFSDynamics>(net, actions, true);
  else
    dynamics = std::make_unique<model::SimpleDynamics>(net.size(), actions, true);
  model::RewardModel reward(net.size(), actions);
  rl::MGPlanner planner(q, *dynamics, reward, rl::MGConfig{});

  Eigen::VectorXd x(2), x_next(2), phi(net.size()), phi_next(net.size()), values(actions);
  double t_q = 0, t_model = 0, t_extract = 0, t_plan = 0;
  long m_phase[4] = {0, 0, 0, 0};
  long learner_steps = 0, pops = 0, mallocs = 0;
  const long warmup = std::min(10L, episodes / 2);
  auto seconds = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  double returns_last = 0;
  for (long ep = 0; ep < episodes; ++ep) {
    const bool timed = ep >= warmup;
    world.reset();
    learner.startEpisode();
    x = world.x();
    net.features(x, phi);
    double ret = 0;
    bool done = false;
    if (timed) {
      g_mallocs = 0;
      g_counting_mallocs = true;
    }
    while (!done) {
      q.choiceValues(phi, values);
      const int a = fa::boltzmannSelect(values, 0.01, [&] { return u01(gen); });
      double r = 0;
      maze2d::StepResult s;
      for (int k = 0; k < steps_per_action && !done; ++k) {
        s = world.step(moves.command(a));
        r += s.reward;
        done = s.done();
      }
      ret += r;
      x_next = world.x();
      net.features(x_next, phi_next);
      const bool terminal = s.reached_goal || s.out_of_plane;
      long m0 = g_mallocs.load();
      const auto t0 = Clock::now();
      learner.update(phi, {a, nullptr}, r, terminal ? nullptr : &phi_next, 0.1);
      const auto t1 = Clock::now();
      long m1 = g_mallocs.load();
      dynamics->update(x, phi, a, x_next, phi_next, 0.1);
      reward.update(phi, a, r, 0.1);
      planner.enqueue(phi, learner.tdError());
      const auto t2 = Clock::now();
      long m2 = g_mallocs.load();
      // What planning would extract on its first pop, timed apart from the sweeping itself.
      if (!planner.queue().empty())
        for (int b = 0; b < actions; ++b) dynamics->transitionMatrix(b);
      const auto t3 = Clock::now();
      long m3 = g_mallocs.load();
      const int popped = planner.plan();
      const auto t4 = Clock::now();
      if (timed) {
        t_q += seconds(t0, t1);
        t_model += seconds(t1, t2);
        t_extract += seconds(t2, t3);
        t_plan += seconds(t3, t4);
        pops += popped;
        m_phase[0] += m1 - m0;
        m_phase[1] += m2 - m1;
        m_phase[2] += m3 - m2;
        m_phase[3] += g_mallocs.load() - m3;
        ++learner_steps;
      }
      std::swap(x, x_next);
      std::swap(phi, phi_next);
    }
    if (timed) {
      g_counting_mallocs = false;
      mallocs += g_mallocs.load();
    }
    returns_last = ret;
  }
  const double n = static_cast<double>(learner_steps);
  std::printf("Dyna-MG (%s), easy maze (layout 3, windless), 64 BFs, 4 actions, N_pln 5, %ld "
              "episodes (%ld warm-up), last return %.3f\n",
              kind.c_str(), episodes, warmup, returns_last);
  std::printf("per learner step (one action = %d control steps), over %ld steps:\n",
              steps_per_action, learner_steps);
  std::printf("  Q(0) update        %8.2f us\n", 1e6 * t_q / n);
  std::printf("  model updates      %8.2f us  (dynamics and reward, and the queue's lines 15-17)\n",
              1e6 * t_model / n);
  std::printf("  F_a extraction     %8.2f us  (%ld extractions in the whole run, %.2f per step)\n",
              1e6 * t_extract / n, dynamics->extractions(),
              static_cast<double>(dynamics->extractions()) / static_cast<double>(learner_steps));
  std::printf("  planning           %8.2f us  (%.2f pops per step; target <= 20 us)\n",
              1e6 * t_plan / n, static_cast<double>(pops) / n);
  std::printf("  heap allocations   %ld in the timed loop (Q %ld, models %ld, extraction %ld, "
              "planning %ld)\n",
              mallocs, m_phase[0], m_phase[1], m_phase[2], m_phase[3]);
  return 0;
}
