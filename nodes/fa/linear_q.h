// LFA-NGnet of section 2.2.1: Q(x, u) = theta_u^T phi(x) over a discrete action set.
#pragma once

#include <Eigen/Core>

#include "nodes/fa/action_value_function.h"

namespace skygraph::fa {

class LinearQ final : public ActionValueFunction {
 public:
  // theta = 0: learning from scratch. Throws std::invalid_argument unless both sizes are >= 1.
  LinearQ(Eigen::Index feature_size, int action_count);

  Eigen::Index featureSize() const override { return feature_size_; }
  Eigen::Index parameterSize() const override { return theta_.size(); }
  int choiceCount() const override { return action_count_; }
  void choiceValues(const Eigen::VectorXd& phi, Eigen::VectorXd& values) const override;
  double maxValue(const Eigen::VectorXd& phi) const override;
  double value(const Eigen::VectorXd& phi, const ActionRef& a) const override;
  void addGradient(const Eigen::VectorXd& phi, const ActionRef& a, double scale,
                   Eigen::VectorXd& target) const override;
  Eigen::VectorXd& parameters() override { return theta_; }
  const Eigen::VectorXd& parameters() const override { return theta_; }
  bool isLinear() const override { return true; }

  // theta_a, the block of parameters() that belongs to action a.
  Eigen::Ref<Eigen::VectorXd> actionParameters(int a);
  Eigen::Ref<const Eigen::VectorXd> actionParameters(int a) const;

 private:
  void check(const Eigen::VectorXd& phi) const;
  int checkedAction(const ActionRef& a) const;

  Eigen::Map<const Eigen::MatrixXd> table() const;

  Eigen::Index feature_size_;
  int action_count_;
  mutable Eigen::VectorXd scratch_;  // Q(x, .) for maxValue; one thread per instance
  // theta = (theta_1^T, ..., theta_|U|^T)^T, the layout of section 2.2.1.
  Eigen::VectorXd theta_;
};

}  // namespace skygraph::fa
