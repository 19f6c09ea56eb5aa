#include "nodes/fa/linear_q.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace skygraph::fa {

LinearQ::LinearQ(Eigen::Index feature_size, int action_count)
    : feature_size_(feature_size), action_count_(action_count) {
  if (feature_size < 1 || action_count < 1)
    throw std::invalid_argument("LinearQ: feature size and action count must be >= 1, got " +
                                std::to_string(feature_size) + " and " +
                                std::to_string(action_count));
  theta_ = Eigen::VectorXd::Zero(feature_size * action_count);
  scratch_ = Eigen::VectorXd::Zero(action_count);
}

void LinearQ::check(const Eigen::VectorXd& phi) const {
  if (phi.size() != feature_size_)
    throw std::invalid_argument("LinearQ: phi has " + std::to_string(phi.size()) +
                                " elements, expected " + std::to_string(feature_size_));
}

int LinearQ::checkedAction(const ActionRef& a) const {
  if (a.index < 0 || a.index >= action_count_)
    throw std::out_of_range("LinearQ: action " + std::to_string(a.index) + " is outside 0.." +
                            std::to_string(action_count_ - 1));
  return a.index;
}

Eigen::Ref<Eigen::VectorXd> LinearQ::actionParameters(int a) {
  return theta_.segment(checkedAction({a}) * feature_size_, feature_size_);
}

Eigen::Ref<const Eigen::VectorXd> LinearQ::actionParameters(int a) const {
  return theta_.segment(checkedAction({a}) * feature_size_, feature_size_);
}

// theta seen as the |K| x |U| matrix whose column u is theta_u, so that all Q(x, u) are one
// matrix-vector product (the hot path of every action).
Eigen::Map<const Eigen::MatrixXd> LinearQ::table() const {
  return Eigen::Map<const Eigen::MatrixXd>(theta_.data(), feature_size_, action_count_);
}

void LinearQ::choiceValues(const Eigen::VectorXd& phi, Eigen::VectorXd& values) const {
  check(phi);
  values.resize(action_count_);
  values.noalias() = table().transpose() * phi;
}

double LinearQ::maxValue(const Eigen::VectorXd& phi) const {
  check(phi);
  scratch_.noalias() = table().transpose() * phi;
  return scratch_.maxCoeff();
}

double LinearQ::value(const Eigen::VectorXd& phi, const ActionRef& a) const {
  check(phi);
  return theta_.segment(checkedAction(a) * feature_size_, feature_size_).dot(phi);
}

void LinearQ::addGradient(const Eigen::VectorXd& phi, const ActionRef& a, double scale,
                          Eigen::VectorXd& target) const {
  check(phi);
  if (target.size() != theta_.size())
    throw std::invalid_argument("LinearQ: gradient target has " + std::to_string(target.size()) +
                                " elements, expected " + std::to_string(theta_.size()));
  // grad_theta Q = (delta_1u phi^T, ..., delta_|U|u phi^T)^T: only block u is non-zero.
  target.segment(checkedAction(a) * feature_size_, feature_size_) += scale * phi;
}

}  // namespace skygraph::fa
