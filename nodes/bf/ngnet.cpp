#include "nodes/bf/ngnet.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace skygraph::bf {
namespace {

// A covariance whose eigenvalues span more than 1e12 cannot be inverted meaningfully in double.
constexpr double kSingularRatio = 1e-12;

// SkyAI gives an undivided, zero-width dimension this inverse variance so it does not discriminate.
constexpr double kFlatInverseVariance = 1e-6;

std::string describeBf(std::size_t k, const Gaussian& g, Eigen::Index dim) {
  std::ostringstream s;
  s << "BF " << k << ": ";
  if (g.mu.size() != dim) {
    s << "mean has dimension " << g.mu.size() << ", expected " << dim;
    return s.str();
  }
  if (g.sigma.rows() != dim || g.sigma.cols() != dim) {
    s << "covariance is " << g.sigma.rows() << "x" << g.sigma.cols() << ", expected " << dim << "x"
      << dim;
    return s.str();
  }
  if (!g.mu.allFinite() || !g.sigma.allFinite()) {
    s << "mean or covariance has a non-finite entry";
    return s.str();
  }
  const double scale = g.sigma.cwiseAbs().maxCoeff();
  if ((g.sigma - g.sigma.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
    s << "covariance is not symmetric";
    return s.str();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(g.sigma, Eigen::EigenvaluesOnly);
  const double lo = eig.eigenvalues().minCoeff();
  const double hi = eig.eigenvalues().maxCoeff();
  const double tol = kSingularRatio * std::max(hi, 0.0);
  if (lo < -tol) {
    s << "covariance is not positive definite (smallest eigenvalue " << lo << ")";
  } else if (hi <= 0.0 || lo <= tol) {
    s << "covariance is singular (eigenvalues " << lo << " .. " << hi << ")";
  } else {
    return {};
  }
  return s.str();
}

double symmetricNoise(const UniformSource& uniform, double half_width) {
  return half_width * (2.0 * uniform() - 1.0);
}

}  // namespace

std::vector<std::string> validate(const std::vector<Gaussian>& bfs) {
  std::vector<std::string> problems;
  if (bfs.empty()) {
    problems.push_back("no basis functions");
    return problems;
  }
  const Eigen::Index dim = bfs.front().mu.size();
  if (dim == 0) problems.push_back("BF 0: mean has dimension 0");
  for (std::size_t k = 0; k < bfs.size() && dim > 0; ++k) {
    std::string p = describeBf(k, bfs[k], dim);
    if (!p.empty()) problems.push_back(std::move(p));
  }
  return problems;
}

NGnet::NGnet(std::vector<Gaussian> bfs) : bfs_(std::move(bfs)) {
  const auto problems = validate(bfs_);
  if (!problems.empty()) {
    std::string message = "invalid NGnet:";
    for (const auto& p : problems) message += "\n  " + p;
    throw std::invalid_argument(message);
  }
  dim_ = bfs_.front().mu.size();
  whiten_.reserve(bfs_.size());
  log_norm_.resize(size());
  for (std::size_t k = 0; k < bfs_.size(); ++k) {
    const Eigen::LLT<Eigen::MatrixXd> llt(bfs_[k].sigma);
    const Eigen::MatrixXd l = llt.matrixL();
    whiten_.push_back(
        l.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(dim_, dim_)));
    // -0.5 log det Sigma = -sum log L_ii
    log_norm_(static_cast<Eigen::Index>(k)) = -l.diagonal().array().log().sum();
  }
}

double NGnet::mahalanobis2(Eigen::Index k, const Eigen::VectorXd& x) const {
  const Eigen::MatrixXd& w = whiten_[static_cast<std::size_t>(k)];
  const Eigen::VectorXd& mu = bfs_[static_cast<std::size_t>(k)].mu;
  double q = 0.0;
  for (Eigen::Index i = 0; i < dim_; ++i) {
    double s = 0.0;
    for (Eigen::Index j = 0; j <= i; ++j) s += w(i, j) * (x(j) - mu(j));
    q += s * s;
  }
  // x is finite here, so NaN can only come from inf - inf after an overflow.
  return std::isnan(q) ? std::numeric_limits<double>::infinity() : q;
}

void NGnet::farKeys(Eigen::Index k, const Eigen::VectorXd& x, double inv_scale, double& a,
                    double& b) const {
  const Eigen::MatrixXd& w = whiten_[static_cast<std::size_t>(k)];
  const Eigen::VectorXd& mu = bfs_[static_cast<std::size_t>(k)].mu;
  a = 0.0;
  b = 0.0;
  for (Eigen::Index i = 0; i < dim_; ++i) {
    double s = 0.0;
    double t = 0.0;
    for (Eigen::Index j = 0; j <= i; ++j) {
      s += w(i, j) * (x(j) * inv_scale);
      t += w(i, j) * mu(j);
    }
    a += s * s;
    b -= 2.0 * s * t;
  }
}

void NGnet::farLimit(const Eigen::VectorXd& x, Eigen::VectorXd& phi) const {
  // With S = max|x_j|, q_k = S^2 a_k + S b_k + O(1), so as S grows eq. 2.4 puts all weight on the
  // BFs that minimize a_k and then b_k.
  const double inv_scale = 1.0 / x.cwiseAbs().maxCoeff();
  const Eigen::Index n = size();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double a = 0.0;
  double b = 0.0;
  double best_a = kInf;
  for (Eigen::Index k = 0; k < n; ++k) {
    farKeys(k, x, inv_scale, a, b);
    phi(k) = a;
    best_a = std::min(best_a, a);
  }
  double best_b = kInf;
  for (Eigen::Index k = 0; k < n; ++k) {
    if (phi(k) == best_a) {
      farKeys(k, x, inv_scale, a, b);
      phi(k) = b;
      best_b = std::min(best_b, b);
    } else {
      phi(k) = kInf;
    }
  }
  double ties = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    phi(k) = phi(k) == best_b ? 1.0 : 0.0;
    ties += phi(k);
  }
  phi /= ties;
}

void NGnet::features(const Eigen::VectorXd& x, Eigen::VectorXd& phi) const {
  if (x.size() != dim_) throw std::invalid_argument("NGnet::features: x has the wrong dimension");
  const Eigen::Index n = size();
  if (phi.size() != n) phi.resize(n);
  if (!x.allFinite()) {
    phi.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }

  // Work in log G and subtract the largest: far from every center all G underflow to 0 and the
  // plain ratio of eq. 2.4 would be 0/0.
  double max_log = -std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < n; ++k) {
    phi(k) = log_norm_(k) - 0.5 * mahalanobis2(k, x);
    max_log = std::max(max_log, phi(k));
  }
  if (std::isinf(max_log)) {
    farLimit(x, phi);
    return;
  }
  double sum = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    phi(k) = std::exp(phi(k) - max_log);
    sum += phi(k);
  }
  phi /= sum;
}

std::vector<Gaussian> gridAllocation(const GridSpec& spec) {
  const Eigen::Index dim = spec.min.size();
  if (dim == 0 || spec.max.size() != dim || static_cast<Eigen::Index>(spec.count.size()) != dim) {
    throw std::invalid_argument("gridAllocation: min, max and count must have the same size > 0");
  }
  if (spec.inverse_variance.size() != 0 && spec.inverse_variance.size() != dim) {
    throw std::invalid_argument("gridAllocation: inverse_variance must be empty or of size D");
  }
  Eigen::VectorXd spacing(dim);
  Eigen::VectorXd inverse_variance(dim);
  std::size_t total = 1;
  for (Eigen::Index d = 0; d < dim; ++d) {
    const int c = spec.count[static_cast<std::size_t>(d)];
    if (c < 1) throw std::invalid_argument("gridAllocation: every count must be >= 1");
    if (!(spec.min(d) <= spec.max(d))) throw std::invalid_argument("gridAllocation: max < min");
    const double width = spec.max(d) - spec.min(d);
    spacing(d) = c > 1 ? width / (c - 1) : width;
    if (spec.inverse_variance.size() == dim) {
      inverse_variance(d) = spec.inverse_variance(d);
    } else if (spacing(d) > 0.0) {
      const double sd = spec.width_factor * spacing(d) / 2.0;
      inverse_variance(d) = 1.0 / (sd * sd);
    } else {
      inverse_variance(d) = kFlatInverseVariance;
    }
    total *= static_cast<std::size_t>(c);
  }

  const Eigen::MatrixXd sigma = inverse_variance.cwiseInverse().asDiagonal();
  std::vector<Gaussian> bfs;
  bfs.reserve(total);
  std::vector<int> index(static_cast<std::size_t>(dim), 0);
  for (std::size_t k = 0; k < total; ++k) {
    Gaussian g{Eigen::VectorXd(dim), sigma};
    for (Eigen::Index d = 0; d < dim; ++d) {
      const int c = spec.count[static_cast<std::size_t>(d)];
      const int i = index[static_cast<std::size_t>(d)];
      g.mu(d) = c == 1 ? 0.5 * (spec.min(d) + spec.max(d)) : spec.min(d) + spacing(d) * i;
    }
    bfs.push_back(std::move(g));
    for (std::size_t d = 0; d < index.size(); ++d) {
      if (++index[d] < spec.count[d]) break;
      index[d] = 0;
    }
  }
  return bfs;
}

std::vector<Gaussian> gridAllocation(const GridSpec& spec, const GridNoise& noise,
                                     const UniformSource& uniform) {
  std::vector<Gaussian> bfs = gridAllocation(spec);
  for (Gaussian& g : bfs) {
    const Eigen::Index dim = g.mu.size();
    for (Eigen::Index d = 0; d < dim; ++d) g.mu(d) += symmetricNoise(uniform, noise.center);
    Eigen::MatrixXd precision = g.sigma.inverse();
    for (Eigen::Index d = 0; d < dim; ++d) {
      precision(d, d) += symmetricNoise(uniform, noise.inverse_variance);
    }
    for (Eigen::Index i = 0; i < dim; ++i) {
      for (Eigen::Index j = i + 1; j < dim; ++j) {
        precision(i, j) += symmetricNoise(uniform, noise.inverse_covariance);
        precision(j, i) = precision(i, j);
      }
    }
    // A noisy precision that is not positive definite shows up in validate() as such.
    g.sigma = precision.inverse();
    g.sigma = 0.5 * (g.sigma + g.sigma.transpose());
  }
  return bfs;
}

GridSpec maze2dGrid() {
  // SkyAI's shipped Maze2D NGnet (benchmarks/maze2d ngnet222g.dat) has its centers within 0.05
  // of an 8x8 grid over [-1.1,1.1]^2, so they spread over about [-1.15,1.15]^2, and its Sigma^{-1}
  // are around 100 I.
  GridSpec spec;
  spec.min = Eigen::Vector2d(-1.1, -1.1);
  spec.max = Eigen::Vector2d(1.1, 1.1);
  spec.count = {8, 8};
  spec.inverse_variance = Eigen::Vector2d(100.0, 100.0);
  return spec;
}

GridNoise maze2dGridNoise() {
  // That file's Sigma^{-1} diagonals lie in 50..150 and off-diagonals within +-44. Keeping the
  // off-diagonal below the smallest diagonal keeps every 2x2 precision positive definite.
  return GridNoise{0.05, 50.0, 45.0};
}

}  // namespace skygraph::bf
