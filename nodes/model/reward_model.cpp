#include "nodes/model/reward_model.h"

#include <Eigen/QR>
#include <stdexcept>
#include <string>

namespace skygraph::model {

RewardModel::RewardModel(Eigen::Index feature_size, int action_count) {
  if (feature_size < 1 || action_count < 1)
    throw std::invalid_argument("a reward model needs at least one feature and one action");
  b_ = Eigen::MatrixXd::Zero(feature_size, action_count);
}

void RewardModel::check(const Eigen::VectorXd& phi, int a) const {
  if (a < 0 || a >= actionCount())
    throw std::invalid_argument("action " + std::to_string(a) + " is not one of the model's " +
                                std::to_string(actionCount()));
  if (phi.size() != featureSize())
    throw std::invalid_argument("phi has " + std::to_string(phi.size()) +
                                " features; the reward model has " +
                                std::to_string(featureSize()));
}

double RewardModel::predict(const Eigen::VectorXd& phi, int a) const {
  check(phi, a);
  return b_.col(a).dot(phi);
}

void RewardModel::update(const Eigen::VectorXd& phi, int a, double reward, double alpha) {
  check(phi, a);
  const double error = reward - b_.col(a).dot(phi);
  b_.col(a) += (alpha * error) * phi;
}

void RewardModel::embedSources(const Eigen::MatrixXd& phi, const Eigen::VectorXd& rewards) {
  if (phi.cols() != featureSize() || phi.rows() != rewards.size() || rewards.size() == 0)
    throw std::invalid_argument("reward sources: need one row phi(x_i)^T of " +
                                std::to_string(featureSize()) + " features per reward R_i");
  const Eigen::VectorXd b = phi.completeOrthogonalDecomposition().solve(rewards);
  for (Eigen::Index a = 0; a < b_.cols(); ++a) b_.col(a) = b;
}

void RewardModel::load(const Json& j) {
  Eigen::MatrixXd b;
  if (!j.contains("b")) throw std::invalid_argument("the reward model's state lacks \"b\"");
  if (auto e = fromJson(j.at("b"), b)) throw std::invalid_argument("\"b\": " + *e);
  if (b.rows() != b_.rows() || b.cols() != b_.cols())
    throw std::invalid_argument("\"b\" is " + std::to_string(b.rows()) + "x" +
                                std::to_string(b.cols()) + ", not " + std::to_string(b_.rows()) +
                                "x" + std::to_string(b_.cols()));
  b_ = b;
}

}  // namespace skygraph::model
