#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

namespace skygraph::bf {

// One G(x; mu_k, Sigma_k) of eq. 2.4.
struct Gaussian {
  Eigen::VectorXd mu;
  Eigen::MatrixXd sigma;
};

// Returns a draw of U[0,1); the caller owns seeding so allocations are reproducible.
using UniformSource = std::function<double()>;

// Problems such as "BF 3: covariance is singular ..."; empty when every BF is usable.
std::vector<std::string> validate(const std::vector<Gaussian>& bfs);

// Normalized Gaussian network, eq. 2.4.
class NGnet {
 public:
  // Throws std::invalid_argument carrying validate()'s messages.
  explicit NGnet(std::vector<Gaussian> bfs);

  Eigen::Index size() const { return static_cast<Eigen::Index>(bfs_.size()); }
  Eigen::Index dimension() const { return dim_; }
  const std::vector<Gaussian>& bfs() const { return bfs_; }

  // phi_k(x) for all k; finite for any finite x, NaN for a non-finite x.
  // Does not allocate unless phi.size() != size().
  // Throws std::invalid_argument when x.size() != dimension().
  void features(const Eigen::VectorXd& x, Eigen::VectorXd& phi) const;

 private:
  double mahalanobis2(Eigen::Index k, const Eigen::VectorXd& x) const;
  // For an x so far away that every mahalanobis2 overflows.
  void farKeys(Eigen::Index k, const Eigen::VectorXd& x, double inv_scale, double& a,
               double& b) const;
  void farLimit(const Eigen::VectorXd& x, Eigen::VectorXd& phi) const;

  std::vector<Gaussian> bfs_;
  Eigen::Index dim_ = 0;
  // L_k^{-1} with Sigma_k = L_k L_k^T, so (x-mu)^T Sigma^{-1} (x-mu) = |L^{-1}(x-mu)|^2.
  std::vector<Eigen::MatrixXd> whiten_;
  // log of G's normalizer up to the (2 pi)^{-D/2} that cancels in eq. 2.4.
  Eigen::VectorXd log_norm_;
};

// Grid allocation (section 2.3.1). Centers: count[d] points from min[d] to max[d] (one point sits
// at the midpoint); BF order runs the first dimension fastest, like SkyAI's gen-grid.
struct GridSpec {
  Eigen::VectorXd min;
  Eigen::VectorXd max;
  std::vector<int> count;
  // SkyAI gen-grid's "auto" covariance: standard deviation = width_factor * spacing / 2.
  double width_factor = 0.75;
  // If given (size D), Sigma^{-1} = diag(inverse_variance) replaces the spacing rule.
  Eigen::VectorXd inverse_variance;
};

// Half-widths of uniform noise. Covariance noise is applied to Sigma^{-1}, the form SkyAI stores.
struct GridNoise {
  double center = 0.0;
  double inverse_variance = 0.0;    // diagonal of Sigma^{-1}
  double inverse_covariance = 0.0;  // off-diagonal of Sigma^{-1}, kept symmetric
};

// Throws std::invalid_argument on inconsistent sizes, count < 1 or max < min.
std::vector<Gaussian> gridAllocation(const GridSpec& spec);
std::vector<Gaussian> gridAllocation(const GridSpec& spec, const GridNoise& noise,
                                     const UniformSource& uniform);

// Maze2D's 64 BFs on an 8x8 grid with noise (section 2.4.1).
GridSpec maze2dGrid();
GridNoise maze2dGridNoise();

}  // namespace skygraph::bf
