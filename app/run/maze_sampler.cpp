#include "app/run/maze_sampler.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "nodes/action/dcob_node.h"
#include "nodes/action/radial_node.h"
#include "nodes/bf/ngnet_node.h"
#include "nodes/fa/fa_nodes.h"
#include "nodes/model/model_nodes.h"
#include "sims/maze2d/maze2d_node.h"

namespace skygraph::app {

namespace {

double wallClock() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

const bf::NGnet* network(Module* bf) {
  if (!bf) return nullptr;
  return &static_cast<OutPort<bf::NGnet>*>(bf->port("bfs"))->get();
}

}  // namespace

void MazeSampler::locate(Graph& g, EpisodeLoop& loop) {
  // Everything found before is forgotten: a module it pointed into may be gone.
  *this = MazeSampler{};
  located_ = true;
  for (const auto& m : g.modules()) seen_.push_back(m.get());
  episode_now_ = &static_cast<OutPort<int>*>(loop.port("episode"))->get();
  return_now_ = &static_cast<OutPort<double>*>(loop.port("return"))->get();
  for (const auto& m : g.modules()) {
    if (auto* z = dynamic_cast<Maze2D*>(m.get()); z && !maze_) maze_ = z;
    if (dynamic_cast<NGnetNode*>(m.get()) && !bf_) bf_ = m.get();
    if ((dynamic_cast<DCOBNode*>(m.get()) || dynamic_cast<WFDCOBNode*>(m.get()) ||
         dynamic_cast<RadialActionsNode*>(m.get()) || dynamic_cast<RadialWiresNode*>(m.get())) &&
        !action_)
      action_ = m.get();
    if (PortBase* p = m->port("avf"); p && p->kind() == PortKind::DataOut && !q_)
      q_ = &static_cast<OutPort<fa::ActionValueFunction*>*>(p)->get();
    if (auto* d = dynamic_cast<DynamicsModelNode*>(m.get()); d && !model_) model_ = &d->model.get();
  }
  if (!maze_) return;
  base_.valid = true;
  x_ = &maze_->state.get();
  const maze2d::Layout& l = maze_->world().layout();
  for (const auto& w : l.walls) base_.walls.push_back({w.p1.x(), w.p1.y(), w.p2.x(), w.p2.y()});
  base_.start = {l.start.x(), l.start.y()};
  base_.goal = {l.goal.x(), l.goal.y()};
  base_.goal_radius = l.goal_radius;
  base_.half_size = l.plane.x1_max;
  // The wind as the world computes it (eq. B.1), on the view's grid: the formula lives once.
  base_.rho_w1 = l.wind.rho_w1;
  base_.rho_w2 = l.wind.rho_w2;
  if (!maze_->world().options().windless) {
    const int n = 11;
    base_.wind_n = n;
    const double h = base_.half_size;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector2d w = maze2d::wind(
            l.wind, Eigen::Vector2d(-h + (i + 0.5) * 2 * h / n, -h + (j + 0.5) * 2 * h / n));
        base_.wind.push_back({w.x(), w.y()});
      }
  }
  if (auto* radial = dynamic_cast<RadialActionsNode*>(action_)) {
    // Action k moves towards angle 2 pi k / N from +y, counter-clockwise (see fillValues).
    static const char* compass[] = {"N", "NW", "W", "SW", "S", "SE", "E", "NE"};
    const int n = radial->directions();
    for (int k = 0; k < n; ++k) {
      const double deg = 360.0 * k / n;
      const int c = static_cast<int>(std::lround(deg / 45.0)) % 8;
      base_.action_labels.push_back(std::abs(deg - 45.0 * std::lround(deg / 45.0)) < 1e-9
                                        ? compass[c]
                                        : "direction " + std::to_string(k) + " (" +
                                              std::to_string(static_cast<int>(deg)) + " deg)");
    }
  }
  if (const bf::NGnet* net = network(bf_); net && net->dimension() == 2) {
    for (const auto& b : net->bfs())
      base_.bfs.push_back({{b.mu[0], b.mu[1]}, {b.sigma(0, 0), b.sigma(0, 1), b.sigma(1, 0), b.sigma(1, 1)}});
    if (dynamic_cast<DCOBNode*>(action_) || dynamic_cast<WFDCOBNode*>(action_))
      for (const auto& b : net->bfs()) base_.targets.push_back({b.mu[0], b.mu[1]});
  }
}

void MazeSampler::fillValues(MazeSnapshot& s) {
  const bf::NGnet* net = network(bf_);
  if (!net || !q_ || !*q_ || net->dimension() != 2) return;
  const fa::ActionValueFunction& q = **q_;
  if (q.featureSize() != net->size()) return;
  Eigen::VectorXd x(2), phi, values;
  const int n = 24;
  s.value_nx = s.value_ny = n;
  s.values.resize(static_cast<size_t>(n * n));
  s.greedy_action.resize(static_cast<size_t>(n * n));
  s.greedy_q.resize(static_cast<size_t>(n * n));
  const double h = s.half_size;
  for (int iy = 0; iy < n; ++iy)
    for (int ix = 0; ix < n; ++ix) {
      x << -h + (ix + 0.5) * 2 * h / n, -h + (iy + 0.5) * 2 * h / n;
      net->features(x, phi);
      q.choiceValues(phi, values);
      Eigen::Index best = 0;
      const double v = values.size() > 0 ? values.maxCoeff(&best) : std::nan("");
      const auto i = static_cast<size_t>(iy * n + ix);
      s.values[i] = v;
      s.greedy_action[i] = values.size() > 0 ? static_cast<int>(best) : -1;
      s.greedy_q[i] = v;
    }
  // Greedy arrows: where the best action of each region leads.
  const int m = 10;
  for (int iy = 0; iy < m; ++iy)
    for (int ix = 0; ix < m; ++ix) {
      x << -h + (ix + 0.5) * 2 * h / m, -h + (iy + 0.5) * 2 * h / m;
      net->features(x, phi);
      q.choiceValues(phi, values);
      Eigen::Index best = 0;
      values.maxCoeff(&best);
      Eigen::Vector2d d = Eigen::Vector2d::Zero();
      if (auto* dcob = dynamic_cast<DCOBNode*>(action_)) {
        const auto k = best / static_cast<Eigen::Index>(std::max<size_t>(1, dcob->interval_factors().size()));
        if (k < net->size()) d = net->bfs()[static_cast<size_t>(k)].mu - x;
      } else if (dynamic_cast<WFDCOBNode*>(action_) || dynamic_cast<RadialWiresNode*>(action_)) {
        Eigen::VectorXd u;
        q.choiceAction(static_cast<int>(best), u);
        if (u.size() == 3) d = Eigen::Vector2d(u[1], u[2]) - x;
        if (u.size() == 2) d = Eigen::Vector2d(u[0], u[1]);
      } else if (auto* radial = dynamic_cast<RadialActionsNode*>(action_)) {
        const double a = 2 * M_PI * static_cast<double>(best) / radial->directions();
        d = Eigen::Vector2d(-std::sin(a), std::cos(a));
      }
      if (d.norm() > 0) d *= 0.07 / d.norm();
      s.arrows.push_back({x[0], x[1], d[0], d[1]});
    }
}

void MazeSampler::fillModel(MazeSnapshot& s) {
  const bf::NGnet* net = network(bf_);
  if (!net || !model_ || !*model_ || net->dimension() != 2) return;
  model::FeatureDynamics& m = **model_;
  // A model of many actions (DCOB's) would be a thicket of arrows; the maze's 4 to 16 read well.
  if (m.featureSize() != net->size() || m.actionCount() > 16) return;
  const auto& bfs = net->bfs();
  s.model_arrows.assign(static_cast<size_t>(m.actionCount()), {});
  for (int a = 0; a < m.actionCount(); ++a) {
    // Extracting F_a here (on the engine thread, between steps) computes what planning would:
    // the run's numbers do not change.
    const Eigen::MatrixXd& f = m.transitionMatrix(a);
    for (Eigen::Index i = 0; i < f.cols(); ++i) {
      const Eigen::VectorXd& mu = bfs[static_cast<size_t>(i)].mu;
      Eigen::Vector2d c = Eigen::Vector2d::Zero();
      double mass = 0;
      for (Eigen::Index j = 0; j < f.rows(); ++j) {
        c += f(j, i) * bfs[static_cast<size_t>(j)].mu;
        mass += f(j, i);
      }
      GreedyArrow arrow{mu[0], mu[1], 0.0, 0.0};
      if (mass > 0.05) {
        c /= mass;
        arrow.dx = c[0] - mu[0];
        arrow.dy = c[1] - mu[1];
      }
      s.model_arrows[static_cast<size_t>(a)].push_back(arrow);
    }
  }
}

std::optional<MazeSnapshot> MazeSampler::sample(Graph& g, EpisodeLoop& loop, bool settled,
                                                double period_s) {
  // The canvas may add or remove modules during a run: find the parts again when the modules
  // are not the ones seen last (a few pointer compares per safe point), as the robot's sampler.
  const auto& modules = g.modules();
  bool same = located_ && modules.size() == seen_.size();
  for (size_t i = 0; same && i < modules.size(); ++i) same = modules[i].get() == seen_[i];
  if (!same) locate(g, loop);
  if (!maze_) return std::nullopt;
  const long ep = *episode_now_;
  const bool new_episode = ep != episode_ && !settled;
  if (new_episode) {
    episode_ = ep;
    trajectory_.clear();
  }
  const Eigen::VectorXd& x = *x_;
  if (!settled) trajectory_.push_back({x[0], x[1]});
  const double now = wallClock();
  // At most one snapshot per period, however fast episodes go: each costs a V(x) grid.
  if (!settled && now - last_emit_ < period_s) return std::nullopt;
  last_emit_ = now;
  MazeSnapshot s = base_;
  s.trajectory = trajectory_;
  s.robot = std::array<double, 2>{x[0], x[1]};
  s.episode = static_cast<int>(ep);
  s.episode_return = *return_now_;
  // The V(x) grid evaluates Q of every action at every cell on the engine thread: while a run
  // goes flat out it is redone once twenty times its cost has passed, so it takes at most 5%.
  if (settled || now - last_values_ > std::max(5 * period_s, 20 * values_cost_)) {
    values_ = MazeSnapshot{};
    values_.half_size = s.half_size;
    fillValues(values_);
    fillModel(values_);
    last_values_ = wallClock();
    values_cost_ = last_values_ - now;
  }
  s.value_nx = values_.value_nx;
  s.value_ny = values_.value_ny;
  s.values = values_.values;
  s.greedy_action = values_.greedy_action;
  s.greedy_q = values_.greedy_q;
  s.arrows = values_.arrows;
  s.model_arrows = values_.model_arrows;
  return s;
}

}  // namespace skygraph::app
