#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "nodes/bf/ngnet.h"

namespace skygraph::bf {

// Dynamics-based BF allocation (thesis section 2.3.3): fit the NGnet dynamics model of eq. 2.9,
//   xdot = sum_k (A_k [x; u] + b_k) phi_k(x; mu_k, Sigma_k),  phi_k = G_k(x) / sum_l G_l(x),
// by batch EM with unit division and unit deletion (Sato & Ishii 2000), and take the resulting
// {mu_k, Sigma_k} as BFs (NGnet(result.bfs) accepts them).
//
// Probabilistic model, with xt = [x; u; 1] and W_k = [A_k b_k]:
//   P(x, y, k | u) = (1/K) G(x; mu_k, Sigma_k) N(y; W_k xt, sigma_k^2 I).
// Training works on standardized data (x and u per dimension, y by one common scale), so ridge
// and the covariance floor are dimensionless; everything in the result is in the caller's units.
struct EmNGnetSpec {
  int units = 0;           // K, the number of BFs wanted (>= 1)
  int initial_units = 0;   // K0 in [1, K] picked k-means++ style from the data; 0 means K
  int max_iterations = 200;  // total EM iterations (M-steps) over all phases
  int phase_iterations = 50;  // EM iterations at most between two manipulation checks
  double tolerance = 1e-6;    // a phase has converged when |dJ| <= tolerance * max(|J|, 1)
  // A unit whose posterior weight sum_i P(k|i) is below deletion_threshold * N is deleted.
  double deletion_threshold = 1e-3;
  // A regularizing prior (standardized units), so the M-step for W_k and sigma_k^2 stays well
  // posed: -ridge/2 * (|W_k|_F^2 + 1) / sigma_k^2 is added to the log-likelihood, which gives a
  // ridge regression for W_k.
  double ridge = 1e-5;
  // Every Sigma_k, in standardized units, has eigenvalues >= covariance_floor and a condition
  // number <= max_condition; the M-step is the exact maximizer over those covariances
  // (flooredCovariance). Neither depends on the unit's weight, so a heavy unit whose members lie
  // on a subspace (a quaternion's unit norm) keeps a BF at least sqrt(covariance_floor) = 1% of
  // the data's spread wide in every direction.
  double covariance_floor = 1e-4;
  double max_condition = 1e4;
  // A state dimension whose standard deviation is below constant_spread times the largest one's
  // is standardized by that scale instead of its own: a (near-)constant dimension, such as the
  // lateral motion of a robot that moves in its sagittal plane, holds only rounding noise, and
  // dividing by it would make the BFs resolve that noise. So every result covariance, in the
  // caller's units, has a condition number <= max_condition / constant_spread^2 (1e10).
  double constant_spread = 1e-3;
  // Posteriors P(k|i) below this are dropped (speed for large K): the M-step ignores them, and
  // between full E-steps (every 10th iteration and before every manipulation) only the kept
  // (unit, sample) pairs are re-evaluated, an exact EM step of the posteriors restricted to them.
  // 0 gives plain exact EM.
  double weight_cutoff = 1e-12;
};

struct EmNGnetData {
  Eigen::MatrixXd x;  // N x Dx states
  Eigen::MatrixXd u;  // N x Du commands; may have 0 columns (then any row count)
  Eigen::MatrixXd y;  // N x Dy targets, e.g. xdot
};

struct EmNGnetResult {
  std::vector<Gaussian> bfs;       // mu_k, Sigma_k
  std::vector<Eigen::MatrixXd> W;  // Dy x (Dx + Du + 1): W_k = [A_k b_k]
  Eigen::VectorXd sigma2;          // output noise variance per unit
  Eigen::VectorXd weight;          // sum_i P(k | x_i, y_i) at the final parameters
  // One entry per E-step (the first E-step of a phase evaluates the parameters right after a
  // manipulation; the last entry evaluates the returned parameters).
  std::vector<double> log_likelihood;  // sum_i log sum_k P(x_i, y_i, k | u_i)
  std::vector<double> objective;       // log_likelihood + log priors: EM never decreases it
  // Index into log_likelihood where each EM phase starts; entries inside one phase are plain EM.
  std::vector<std::size_t> phase_begin;
  int divisions = 0;
  int deletions = 0;
  // Swaps (deletions at the full unit count, refilled by division) undone because the
  // re-converged objective did not improve; training ends after one.
  int undone_swaps = 0;
  int iterations = 0;  // M-steps done
};

// Throws std::invalid_argument on empty data, differing row counts, non-finite values, units < 1,
// a bad spec, or fewer than units * (Dx + Du + 1) samples.
EmNGnetResult trainEmNGnet(const EmNGnetData& data, const EmNGnetSpec& spec,
                           const UniformSource& uniform);

// Eq. 2.9 at (x, u). Throws std::invalid_argument on a dimension mismatch or an empty model.
Eigen::VectorXd predict(const EmNGnetResult& model, const Eigen::VectorXd& x,
                        const Eigen::VectorXd& u);

}  // namespace skygraph::bf
