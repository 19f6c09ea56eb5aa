#include "nodes/ls/ucb_boltzmann.h"

#include <cmath>
#include <stdexcept>

namespace skygraph::ls {

double lsdTemperature(double tau_lsd0, double delta, long n_eps) {
  return tau_lsd0 * std::exp(-delta * static_cast<double>(n_eps));
}

Eigen::VectorXd upperBounds(const std::vector<RewardStatistics>& stats, double f_ucb) {
  Eigen::VectorXd r(static_cast<Eigen::Index>(stats.size()));
  for (std::size_t i = 0; i < stats.size(); ++i)
    r[static_cast<Eigen::Index>(i)] = stats[i].ucb(f_ucb);
  return r;
}

Eigen::VectorXd ucbBoltzmannProbabilities(const std::vector<RewardStatistics>& stats,
                                          double f_ucb, double tau) {
  Eigen::VectorXd p;
  fa::boltzmannProbabilities(upperBounds(stats, f_ucb), tau, p);
  return p;
}

int ucbBoltzmannSelect(const std::vector<RewardStatistics>& stats, double f_ucb, double tau,
                       fa::UniformRef uniform) {
  if (stats.empty()) throw std::invalid_argument("UCB-Boltzmann selection over no behavior");
  return fa::boltzmannSelect(upperBounds(stats, f_ucb), tau, uniform);
}

}  // namespace skygraph::ls
