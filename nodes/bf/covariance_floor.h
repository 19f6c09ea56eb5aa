// The M-step's covariance under a floor that does not depend on how much data a unit holds.
#pragma once

#include <Eigen/Core>

namespace skygraph::bf {

// The covariance Sigma that maximizes the Gaussian log-likelihood of a sample with covariance
// `sample` (the weighted scatter over the weight, so the weight itself cannot enter),
//   -(log det Sigma + tr(Sigma^-1 sample)) / 2,
// over the Sigma whose eigenvalues are all >= `floor` and whose condition number is at most
// `max_condition`. With sample = V diag(l) V^T it is V diag(clip(l, tau, max_condition tau)) V^T,
// the tau >= floor that maximizes it being a root of a monotone piecewise-linear function
// (Won, Lim, Kim and Rajaratnam 2013, "Condition-number-regularized covariance estimation").
// Because it is the exact maximizer over a fixed set, EM with it never decreases its objective.
// `sample` must be symmetric positive semidefinite up to rounding; floor > 0, max_condition >= 1.
Eigen::MatrixXd flooredCovariance(const Eigen::MatrixXd& sample, double floor,
                                  double max_condition);

}  // namespace skygraph::bf
