#include "nodes/bf/covariance_floor.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

namespace {

using skygraph::bf::flooredCovariance;

// The Gaussian log-likelihood per sample (up to a constant) of covariance `sigma` for a sample
// with covariance `sample`: -(log det sigma + tr(sigma^-1 sample)) / 2.
double logLikelihood(const Eigen::MatrixXd& sigma, const Eigen::MatrixXd& sample) {
  const Eigen::LLT<Eigen::MatrixXd> llt(sigma);
  const double log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
  return -0.5 * (log_det + llt.solve(sample).trace());
}

Eigen::VectorXd eigenvalues(const Eigen::MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m, Eigen::EigenvaluesOnly).eigenvalues();
}

Eigen::MatrixXd randomRotation(int d, unsigned seed) {
  std::mt19937 g(seed);
  std::normal_distribution<double> n;
  Eigen::MatrixXd a(d, d);
  for (int i = 0; i < d; ++i)
    for (int j = 0; j < d; ++j) a(i, j) = n(g);
  return Eigen::HouseholderQR<Eigen::MatrixXd>(a).householderQ();
}

TEST(CovarianceFloor, ASampleInsideTheBoundsIsKept) {
  const Eigen::MatrixXd v = randomRotation(4, 1);
  const Eigen::MatrixXd sample = v * Eigen::Vector4d(0.5, 1.0, 2.0, 3.0).asDiagonal() * v.transpose();
  const Eigen::MatrixXd sigma = flooredCovariance(sample, 1e-4, 1e4);
  EXPECT_LT((sigma - sample).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(CovarianceFloor, AFlatSampleGetsTheFloorAndTheConditionBound) {
  // A plane in 3-D: one zero eigenvalue, as a heavy unit whose members lie on a subspace has.
  const Eigen::MatrixXd v = randomRotation(3, 2);
  const Eigen::MatrixXd sample = v * Eigen::Vector3d(0.0, 1e-3, 2.0).asDiagonal() * v.transpose();
  for (double kappa : {1e2, 1e4, 1e8}) {
    const Eigen::MatrixXd sigma = flooredCovariance(sample, 1e-4, kappa);
    const Eigen::VectorXd e = eigenvalues(sigma);
    EXPECT_GE(e.minCoeff(), 1e-4 * (1 - 1e-12)) << "kappa " << kappa;
    EXPECT_LE(e.maxCoeff() / e.minCoeff(), kappa * (1 + 1e-9)) << "kappa " << kappa;
    EXPECT_TRUE(sigma.isApprox(sigma.transpose(), 0.0));
    EXPECT_TRUE(Eigen::LLT<Eigen::MatrixXd>(sigma).info() == Eigen::Success);
  }
  // Kappa 1: the best isotropic covariance, the mean eigenvalue.
  const Eigen::MatrixXd iso = flooredCovariance(sample, 1e-4, 1.0);
  EXPECT_LT((iso - Eigen::Matrix3d::Identity() * (2.001 / 3.0)).cwiseAbs().maxCoeff(), 1e-12);
  // All zero (one sample): the floor.
  const Eigen::MatrixXd one = flooredCovariance(Eigen::Matrix3d::Zero(), 1e-4, 1e4);
  EXPECT_LT((one - 1e-4 * Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-18);
}

TEST(CovarianceFloor, ItIsTheBestCovarianceWithinTheBounds) {
  // Against every clip(l, t, kappa t) for t on a fine grid (the form of any maximizer), and
  // against random covariances that satisfy the bounds.
  const Eigen::MatrixXd v = randomRotation(5, 3);
  const Eigen::VectorXd l = (Eigen::VectorXd(5) << 0.0, 2e-6, 3e-3, 0.4, 5.0).finished();
  const Eigen::MatrixXd sample = v * l.asDiagonal() * v.transpose();
  const double floor = 1e-5;
  const double kappa = 1e3;
  const Eigen::MatrixXd best = flooredCovariance(sample, floor, kappa);
  const double best_ll = logLikelihood(best, sample);
  for (int i = 0; i <= 400; ++i) {
    const double t = floor * std::pow(10.0, 6.0 * i / 400.0);
    const Eigen::VectorXd s = l.cwiseMax(t).cwiseMin(kappa * t);
    EXPECT_LE(logLikelihood(v * s.asDiagonal() * v.transpose(), sample), best_ll + 1e-12) << t;
  }
  std::mt19937 g(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::MatrixXd w = randomRotation(5, 100 + trial);
    const double t = floor * std::pow(10.0, 4.0 * u(g));
    Eigen::VectorXd s(5);
    for (int k = 0; k < 5; ++k) s(k) = t * std::pow(kappa, u(g));
    EXPECT_LE(logLikelihood(w * s.asDiagonal() * w.transpose(), sample), best_ll);
  }
}

}  // namespace
