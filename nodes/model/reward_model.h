// The reward model R ~ b_a^T phi(x) (eq. 5.2), learned by b_a += alpha (R - b_a^T phi) phi
// (algorithm 3, line 14), and the prior knowledge of reward sources (section 5.4.2, eq. 5.9):
// b_a = Phi^# R for given (x_i, R_i), for every action.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "engine/core/json_value.h"

namespace skygraph::model {

class RewardModel {
 public:
  // b_a = 0 (NO_RWD_SRC). Throws std::invalid_argument unless both sizes are >= 1.
  RewardModel(Eigen::Index feature_size, int action_count);

  Eigen::Index featureSize() const { return b_.rows(); }
  int actionCount() const { return static_cast<int>(b_.cols()); }
  // b_a, the column of action a.
  Eigen::Ref<const Eigen::VectorXd> b(int a) const { return b_.col(a); }
  const Eigen::MatrixXd& table() const { return b_; }

  double predict(const Eigen::VectorXd& phi, int a) const;
  void update(const Eigen::VectorXd& phi, int a, double reward, double alpha);
  // Eq. 5.9: rows of `phi` are phi(x_i)^T, `rewards` the R_i; every b_a becomes the
  // minimum-norm least-squares solution Phi^# R.
  void embedSources(const Eigen::MatrixXd& phi, const Eigen::VectorXd& rewards);

  Json save() const { return {{"b", toJson(b_)}}; }
  // Throws std::invalid_argument on a wrong shape.
  void load(const Json& j);

 private:
  void check(const Eigen::VectorXd& phi, int a) const;
  Eigen::MatrixXd b_;  // K x |A|
};

}  // namespace skygraph::model
