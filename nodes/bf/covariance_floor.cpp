#include "nodes/bf/covariance_floor.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <vector>

namespace skygraph::bf {

Eigen::MatrixXd flooredCovariance(const Eigen::MatrixXd& sample, double floor,
                                  double max_condition) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (sample + sample.transpose()));
  // Rounding can leave a semidefinite sample's zero eigenvalues slightly negative.
  const Eigen::VectorXd l = eig.eigenvalues().cwiseMax(0.0);
  const double kappa = max_condition;
  // With every eigenvalue clipped to [tau, kappa tau], d/dtau of the negative log-likelihood is
  // h(tau) / tau^2 with h below: nondecreasing and piecewise linear between the breakpoints
  // l_i and l_i / kappa, negative near 0 and >= 0 at max l.
  auto h = [&](double tau) {
    double s = 0.0;
    for (Eigen::Index i = 0; i < l.size(); ++i) {
      if (l(i) < tau) s += tau - l(i);
      if (l(i) > kappa * tau) s += tau - l(i) / kappa;
    }
    return s;
  };
  std::vector<double> breaks;
  for (Eigen::Index i = 0; i < l.size(); ++i) {
    breaks.push_back(l(i));
    breaks.push_back(l(i) / kappa);
  }
  std::sort(breaks.begin(), breaks.end());
  double tau = 0.0;
  double prev = 0.0;
  double h_prev = h(0.0);
  if (h_prev < 0.0) {
    for (double b : breaks) {
      const double hb = h(b);
      if (hb >= 0.0) {
        tau = hb > h_prev ? prev + (b - prev) * (-h_prev) / (hb - h_prev) : b;
        break;
      }
      prev = b;
      h_prev = hb;
    }
  }
  // The likelihood is unimodal in tau, so the best tau >= floor is the root or the floor.
  tau = std::max(tau, floor);
  const Eigen::VectorXd s = l.cwiseMax(tau).cwiseMin(kappa * tau);
  const Eigen::MatrixXd v = eig.eigenvectors();
  Eigen::MatrixXd sigma = v * s.asDiagonal() * v.transpose();
  return 0.5 * (sigma + sigma.transpose());
}

}  // namespace skygraph::bf
