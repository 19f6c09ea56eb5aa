#include "nodes/rl/mg_sweeping.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace skygraph::rl {

void FeatureQueue::resize(Eigen::Index size) {
  priority_ = Eigen::VectorXd::Constant(size, -1.0);
  count_ = 0;
}

void FeatureQueue::clear() {
  priority_.setConstant(-1.0);
  count_ = 0;
}

void FeatureQueue::put(Eigen::Index i, double priority) {
  if (!(priority >= 0)) priority = 0;  // |.| of a NaN: waits, with the lowest priority
  double& p = priority_[i];
  if (p < 0) ++count_;
  if (priority > p) p = priority;
}

Eigen::Index FeatureQueue::pop() {
  Eigen::Index best = -1;
  for (Eigen::Index i = 0; i < priority_.size(); ++i)
    if (priority_[i] >= 0 && (best < 0 || priority_[i] > priority_[best])) best = i;
  if (best >= 0) {
    priority_[best] = -1;
    --count_;
  }
  return best;
}

void FeatureQueue::setPriorities(const Eigen::VectorXd& p) {
  if (p.size() != priority_.size())
    throw std::invalid_argument("the planning queue holds " + std::to_string(p.size()) +
                                " features, not " + std::to_string(priority_.size()));
  priority_ = p;
  count_ = (p.array() >= 0).count();
}

MGPlanner::MGPlanner(fa::LinearQ& q, model::FeatureDynamics& dynamics, model::RewardModel& reward,
                     MGConfig config)
    : q_(q), dynamics_(dynamics), reward_(reward), config_(config) {
  auto need = [](bool ok, const std::string& m) {
    if (!ok) throw std::invalid_argument(m);
  };
  need(config.th1 >= 0 && config.th1 <= 1, "Th_1 must lie in [0, 1]");
  need(config.th2 >= 0 && config.th2 <= 1, "Th_2 must lie in [0, 1]");
  need(config.n_pln >= 0, "N_pln must be >= 0");
  const Eigen::Index k = q.featureSize();
  need(dynamics.featureSize() == k && reward.featureSize() == k,
       "Q has " + std::to_string(k) + " features, the dynamics model " +
           std::to_string(dynamics.featureSize()) + " and the reward model " +
           std::to_string(reward.featureSize()));
  need(dynamics.actionCount() == q.choiceCount() && reward.actionCount() == q.choiceCount(),
       "Q has " + std::to_string(q.choiceCount()) + " actions, the dynamics model " +
           std::to_string(dynamics.actionCount()) + " and the reward model " +
           std::to_string(reward.actionCount()));
  queue_.resize(k);
  pred_.reserve(static_cast<size_t>(k));
  f_.resize(static_cast<size_t>(dynamics.actionCount()));
}

void MGPlanner::predecessors(Eigen::Index i, std::vector<std::pair<Eigen::Index, int>>& out) {
  out.clear();
  const int actions = dynamics_.actionCount();
  // Every F_a is brought up to date once per call, not once per element.
  for (int a = 0; a < actions; ++a) f_[static_cast<size_t>(a)] = &dynamics_.transitionMatrix(a);
  for (Eigen::Index j = 0; j < dynamics_.featureSize(); ++j) {
    if (j == i) continue;
    int best = 0;
    double best_f = (*f_[0])(i, j);
    for (int a = 1; a < actions; ++a) {
      const double f = (*f_[static_cast<size_t>(a)])(i, j);
      if (f > best_f) {
        best_f = f;
        best = a;
      }
    }
    if (best_f > config_.th2) out.emplace_back(j, best);
  }
}

void MGPlanner::enqueue(const Eigen::VectorXd& phi, double td_error) {
  for (Eigen::Index i = 0; i < phi.size(); ++i)
    if (phi[i] > config_.th1) queue_.put(i, std::abs(td_error * phi[i]));
}

int MGPlanner::plan() {
  int pops = 0;
  for (; pops < config_.n_pln && !queue_.empty(); ++pops) {
    const Eigen::Index i = queue_.pop();
    predecessors(i, pred_);
    for (const auto& [j, a] : pred_) {
      const Eigen::MatrixXd& f = dynamics_.transitionMatrix(a);
      // Line 22: delta = b_a[j] + gamma max_a' theta_a'^T (F_a e_j) - theta_a[j].
      double next = -INFINITY;
      for (int b = 0; b < q_.choiceCount(); ++b)
        next = std::max(next, q_.actionParameters(b).dot(f.col(j)));
      auto theta_a = q_.actionParameters(a);
      const double delta = reward_.b(a)[j] + config_.gamma * next - theta_a[j];
      theta_a[j] += config_.alpha * delta;  // line 23
      ++updates_;
      queue_.put(j, std::abs(delta * f(i, j)));  // line 24
    }
  }
  return pops;
}

}  // namespace skygraph::rl
