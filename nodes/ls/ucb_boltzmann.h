// UCB-Boltzmann selection (thesis section 6.4.2): Boltzmann selection (eq. 6.4) over the upper
// confidence bounds R_UCB of the behaviors (eq. 6.3), at a temperature that decays with the
// episode number.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "nodes/fa/selection.h"
#include "nodes/ls/reward_statistics.h"

namespace skygraph::ls {

// tau_lsd = tau_lsd0 exp(-delta N_eps).
double lsdTemperature(double tau_lsd0, double delta, long n_eps);

// R_UCB of each behavior (eq. 6.3).
Eigen::VectorXd upperBounds(const std::vector<RewardStatistics>& stats, double f_ucb);

// pi(B) of eq. 6.4 for each behavior; tau <= 0 is greedy.
Eigen::VectorXd ucbBoltzmannProbabilities(const std::vector<RewardStatistics>& stats,
                                          double f_ucb, double tau);

// An index drawn from pi(B); one uniform draw whatever the statistics.
// Throws std::invalid_argument when there is no behavior to choose from.
int ucbBoltzmannSelect(const std::vector<RewardStatistics>& stats, double f_ucb, double tau,
                       fa::UniformRef uniform);

}  // namespace skygraph::ls
