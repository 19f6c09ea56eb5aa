// MG prioritized sweeping (McMahan and Gordon 2005; Sutton et al. 2008), the planning half of
// Dyna-MG (algorithm 3, lines 15-24) over a linear Q, a feature dynamics model F_a and a reward
// model b_a.
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "nodes/fa/linear_q.h"
#include "nodes/model/feature_dynamics.h"
#include "nodes/model/reward_model.h"

namespace skygraph::rl {

// PQueue of algorithm 3 over feature indices: each index at most once; putting an index that
// waits raises its priority to the larger of the two. pop() takes the highest (the lowest index
// among equals, so runs repeat). Allocates only in resize().
class FeatureQueue {
 public:
  void resize(Eigen::Index size);
  void clear();
  void put(Eigen::Index i, double priority);
  bool empty() const { return count_ == 0; }
  Eigen::Index size() const { return count_; }
  Eigen::Index pop();
  const Eigen::VectorXd& priorities() const { return priority_; }  // -1 where none waits
  void setPriorities(const Eigen::VectorXd& p);  // for checkpoints; -1 where none waits

 private:
  Eigen::VectorXd priority_;
  Eigen::Index count_ = 0;
};

struct MGConfig {
  double gamma = 0.9;  // section 5.5.2
  double alpha = 0.1;
  int n_pln = 5;       // N_pln: pops per real step; 0 is Q(0)-learning
  double th1 = 0.2;    // Th_1: features active enough to enter the queue (line 16)
  double th2 = 0.3;    // Th_2: transitions likely enough to be predecessors (eq. 5.4)
};

class MGPlanner {
 public:
  // The models and q must outlive the planner and agree in sizes; throws std::invalid_argument
  // otherwise, or on a config outside its ranges (Th_1, Th_2 in [0, 1], N_pln >= 0).
  MGPlanner(fa::LinearQ& q, model::FeatureDynamics& dynamics, model::RewardModel& reward,
            MGConfig config);

  const MGConfig& config() const { return config_; }
  void setAlpha(double alpha) { config_.alpha = alpha; }

  // pred(i) of eqs. 5.3-5.4: (j, a) with j != i, a = argmax_a' F_a'[i,j] and F_a[i,j] > Th_2.
  void predecessors(Eigen::Index i, std::vector<std::pair<Eigen::Index, int>>& out);

  // Lines 15-17: every feature with phi_n[i] > Th_1 enters the queue with |delta_n phi_n[i]|.
  void enqueue(const Eigen::VectorXd& phi, double td_error);
  // Lines 18-24: up to N_pln pops, each updating theta_a[j] for (j, a) in pred(i). Returns the
  // number of pops.
  int plan();

  FeatureQueue& queue() { return queue_; }
  const FeatureQueue& queue() const { return queue_; }
  long updates() const { return updates_; }  // theta_a[j] updates so far

 private:
  fa::LinearQ& q_;
  model::FeatureDynamics& dynamics_;
  model::RewardModel& reward_;
  MGConfig config_;
  FeatureQueue queue_;
  std::vector<std::pair<Eigen::Index, int>> pred_;
  std::vector<const Eigen::MatrixXd*> f_;  // F_a, a = 0..|A|-1, in predecessors()
  long updates_ = 0;
};

}  // namespace skygraph::rl
