#include "nodes/bf/em_ngnet.h"

#include "nodes/bf/covariance_floor.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace skygraph::bf {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kLog2Pi = 1.8378770664093454835606594728112;
// Samples per block of the full E-step's stacked product.
constexpr Index kChunk = 128;
// Iterations between full E-steps; the ones in between evaluate only the kept posteriors.
constexpr int kRefresh = 10;

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("trainEmNGnet: " + what);
}

void checkFinite(const MatrixXd& m, const char* name) {
  for (Index j = 0; j < m.cols(); ++j) {
    for (Index i = 0; i < m.rows(); ++i) {
      if (!std::isfinite(m(i, j))) {
        std::ostringstream s;
        s << name << " has a non-finite value at row " << i << ", column " << j;
        fail(s.str());
      }
    }
  }
}

void validateInput(const EmNGnetData& data, const EmNGnetSpec& spec, const UniformSource& uniform) {
  const Index n = data.x.rows();
  if (n == 0 || data.x.cols() == 0) fail("data is empty (x is " + std::to_string(n) + "x" +
                                         std::to_string(data.x.cols()) + ")");
  if (data.y.cols() == 0) fail("y has no columns");
  const bool has_u = data.u.cols() > 0;
  if (data.y.rows() != n || (has_u && data.u.rows() != n)) {
    std::ostringstream s;
    s << "row counts differ: x has " << n << ", y has " << data.y.rows();
    if (has_u) s << ", u has " << data.u.rows();
    fail(s.str());
  }
  checkFinite(data.x, "x");
  checkFinite(data.u, "u");
  checkFinite(data.y, "y");
  if (spec.units < 1) fail("units must be >= 1 (got " + std::to_string(spec.units) + ")");
  if (spec.initial_units < 0 || spec.initial_units > spec.units) {
    fail("initial_units must be in [0, units] (got " + std::to_string(spec.initial_units) + ")");
  }
  if (spec.max_iterations < 1) fail("max_iterations must be >= 1");
  if (spec.phase_iterations < 1) fail("phase_iterations must be >= 1");
  if (!(spec.tolerance >= 0.0)) fail("tolerance must be >= 0");
  if (!(spec.deletion_threshold >= 0.0 && spec.deletion_threshold < 1.0)) {
    fail("deletion_threshold must be in [0, 1)");
  }
  if (!(spec.ridge > 0.0) || !std::isfinite(spec.ridge)) fail("ridge must be > 0");
  if (!(spec.covariance_floor > 0.0) || !std::isfinite(spec.covariance_floor)) {
    fail("covariance_floor must be > 0");
  }
  if (!(spec.max_condition >= 1.0) || !std::isfinite(spec.max_condition)) {
    fail("max_condition must be >= 1");
  }
  if (!(spec.constant_spread > 0.0 && spec.constant_spread <= 1.0)) {
    fail("constant_spread must be in (0, 1]");
  }
  if (!(spec.weight_cutoff >= 0.0 && spec.weight_cutoff < 1.0)) {
    fail("weight_cutoff must be in [0, 1)");
  }
  const Index needed =
      static_cast<Index>(spec.units) * (data.x.cols() + data.u.cols() + 1);
  if (n < needed) {
    std::ostringstream s;
    s << "too few samples: " << n << " < units * (Dx + Du + 1) = " << needed;
    fail(s.str());
  }
  if (!uniform) fail("uniform source is empty");
}

// Parameters in standardized coordinates.
struct Unit {
  VectorXd mu;
  MatrixXd sigma;
  MatrixXd w;  // Dy x Dt
  double s2 = 1.0;
};

// Posteriors kept for the M-step: for unit k, the samples with P(k|i) > weight_cutoff and their
// posteriors, renormalized per sample over the kept units.
struct Members {
  std::vector<Index> sample;
  std::vector<double> post;
};

class Trainer {
 public:
  Trainer(const EmNGnetData& data, const EmNGnetSpec& spec, const UniformSource& uniform)
      : spec_(spec), uniform_(uniform) {
    n_ = data.x.rows();
    dx_ = data.x.cols();
    du_ = data.u.cols();
    dy_ = data.y.cols();
    dt_ = dx_ + du_ + 1;
    standardize(data);
  }

  EmNGnetResult run();

 private:
  // Per-unit quantities of the E-step.
  struct Prepared {
    std::vector<MatrixXd> linv;  // L^-1 with Sigma = L L^T
    VectorXd constant;           // -log K - log det(2 pi Sigma)/2 - Dy log(2 pi sigma^2)/2
    VectorXd half_inv_s2;
    double penalty = 0.0;        // log prior, up to a constant
  };

  void standardize(const EmNGnetData& data);
  void initialize(int k0);
  double uniform01() {
    const double r = uniform_();
    return std::clamp(r, 0.0, std::nextafter(1.0, 0.0));
  }
  Prepared prepare() const;
  // Both return {log-likelihood, objective} in standardized units and refill members_.
  // fullEStep evaluates every (unit, sample) pair and also sets weight_ and error_.
  std::pair<double, double> fullEStep();
  // Evaluates only the pairs in members_: the exact EM step for posteriors restricted to them,
  // whose log-likelihood sum_i log sum_{k kept} P(x_i, y_i, k) bounds the full one from below.
  std::pair<double, double> partialEStep();
  void mStep();
  // Deletes light units and divides heavy-error ones; returns whether anything changed.
  bool manipulate(bool allow_deletion, EmNGnetResult& out);
  void divide(std::size_t k);
  EmNGnetResult finish(EmNGnetResult out) const;

  const EmNGnetSpec& spec_;
  const UniformSource& uniform_;
  Index n_ = 0, dx_ = 0, du_ = 0, dy_ = 0, dt_ = 0;
  MatrixXd z_;  // (Dt + Dy) x N: standardized [x; u; 1; y]
  VectorXd x_mean_, x_scale_, u_mean_, u_scale_, y_mean_;
  double y_scale_ = 1.0;
  std::vector<Unit> units_;
  std::vector<Members> members_;
  VectorXd weight_;  // sum_i P(k|i) at the last full E-step
  VectorXd error_;   // sum_i P(k|i) |y_i - W_k xt_i|^2 at the last full E-step
};

void Trainer::standardize(const EmNGnetData& data) {
  const double constant_spread = spec_.constant_spread;
  auto column_stats = [constant_spread](const MatrixXd& m, VectorXd& mean, VectorXd& scale) {
    mean = m.colwise().mean().transpose();
    scale.resize(m.cols());
    for (Index j = 0; j < m.cols(); ++j) {
      scale(j) = std::sqrt((m.col(j).array() - mean(j)).square().mean());
    }
    const double widest = scale.size() > 0 ? scale.maxCoeff() : 0.0;
    // See EmNGnetSpec::constant_spread; all constant: any common scale will do.
    if (widest > 0.0) {
      scale = scale.cwiseMax(constant_spread * widest);
    } else {
      scale.setOnes();
    }
  };
  column_stats(data.x, x_mean_, x_scale_);
  column_stats(data.u, u_mean_, u_scale_);
  y_mean_ = data.y.colwise().mean().transpose();
  const double y_rms = std::sqrt((data.y.rowwise() - y_mean_.transpose()).array().square().mean());
  y_scale_ = y_rms > 0.0 ? y_rms : 1.0;

  z_.resize(dt_ + dy_, n_);
  z_.topRows(dx_) =
      ((data.x.rowwise() - x_mean_.transpose()).array().rowwise() / x_scale_.transpose().array())
          .transpose();
  if (du_ > 0) {
    z_.middleRows(dx_, du_) = ((data.u.rowwise() - u_mean_.transpose()).array().rowwise() /
                               u_scale_.transpose().array())
                                  .transpose();
  }
  z_.row(dt_ - 1).setOnes();
  z_.bottomRows(dy_) = ((data.y.rowwise() - y_mean_.transpose()) / y_scale_).transpose();
}

// k-means++ picks of k0 centers; the first E-step uses isotropic units of a common width
// (mean squared distance to the nearest center per dimension) that ignore y, i.e. soft k-means.
void Trainer::initialize(int k0) {
  const auto xs = z_.topRows(dx_);
  std::vector<Index> picks;
  VectorXd d2 = VectorXd::Constant(n_, std::numeric_limits<double>::infinity());
  for (int c = 0; c < k0; ++c) {
    Index pick = 0;
    const double total = c == 0 ? 0.0 : d2.sum();
    if (c == 0 || !(total > 0.0) || !std::isfinite(total)) {
      pick = std::min<Index>(static_cast<Index>(uniform01() * static_cast<double>(n_)), n_ - 1);
    } else {
      const double target = uniform01() * total;
      double acc = 0.0;
      pick = n_ - 1;
      for (Index i = 0; i < n_; ++i) {
        acc += d2(i);
        if (acc > target && d2(i) > 0.0) {
          pick = i;
          break;
        }
      }
    }
    picks.push_back(pick);
    d2 = d2.cwiseMin((xs.colwise() - xs.col(pick)).colwise().squaredNorm().transpose());
  }
  double h2 = d2.mean() / static_cast<double>(dx_);
  if (!(h2 > 0.0)) h2 = 1.0;
  units_.clear();
  for (Index pick : picks) {
    Unit u;
    u.mu = xs.col(pick);
    u.sigma = h2 * MatrixXd::Identity(dx_, dx_);
    u.w = MatrixXd::Zero(dy_, dt_);
    u.s2 = 1e100;  // y carries no information yet
    units_.push_back(std::move(u));
  }
  fullEStep();
  mStep();
}

Trainer::Prepared Trainer::prepare() const {
  const Index k = static_cast<Index>(units_.size());
  Prepared p;
  p.constant.resize(k);
  p.half_inv_s2.resize(k);
  const MatrixXd eye = MatrixXd::Identity(dx_, dx_);
  for (Index j = 0; j < k; ++j) {
    const Unit& u = units_[static_cast<std::size_t>(j)];
    const Eigen::LLT<MatrixXd> llt(u.sigma);
    if (llt.info() != Eigen::Success) {
      throw std::runtime_error("trainEmNGnet: a covariance lost positive definiteness");
    }
    p.linv.push_back(llt.matrixL().solve(eye));
    const double log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
    p.constant(j) = -std::log(static_cast<double>(k)) -
                    0.5 * (static_cast<double>(dx_) * kLog2Pi + log_det) -
                    0.5 * static_cast<double>(dy_) * (kLog2Pi + std::log(u.s2));
    p.half_inv_s2(j) = 0.5 / u.s2;
    p.penalty -= 0.5 * spec_.ridge * (u.w.squaredNorm() + 1.0) / u.s2;
  }
  return p;
}

std::pair<double, double> Trainer::fullEStep() {
  const Prepared p = prepare();
  const Index k = static_cast<Index>(units_.size());
  const Index stride = dx_ + dy_;
  // Rows of unit j: [L^-1, 0, -L^-1 mu] (whitened x - mu), then W_j (prediction).
  MatrixXd stacked = MatrixXd::Zero(k * stride, dt_);
  for (Index j = 0; j < k; ++j) {
    const Unit& u = units_[static_cast<std::size_t>(j)];
    const MatrixXd& linv = p.linv[static_cast<std::size_t>(j)];
    stacked.block(j * stride, 0, dx_, dx_) = linv;
    stacked.block(j * stride, dt_ - 1, dx_, 1) = -linv * u.mu;
    stacked.block(j * stride + dx_, 0, dy_, dt_) = u.w;
  }
  members_.assign(static_cast<std::size_t>(k), {});
  weight_ = VectorXd::Zero(k);
  error_ = VectorXd::Zero(k);
  const double cutoff = spec_.weight_cutoff;
  double ll = 0.0;
  MatrixXd prod, lp(k, kChunk), res2(k, kChunk);
  for (Index i0 = 0; i0 < n_; i0 += kChunk) {
    const Index b = std::min(kChunk, n_ - i0);
    prod.noalias() = stacked * z_.block(0, i0, dt_, b);
    const auto yb = z_.block(dt_, i0, dy_, b);
    for (Index j = 0; j < k; ++j) {
      res2.row(j).head(b) = (yb - prod.middleRows(j * stride + dx_, dy_)).colwise().squaredNorm();
      lp.row(j).head(b) =
          (p.constant(j) - 0.5 * prod.middleRows(j * stride, dx_).colwise().squaredNorm().array() -
           p.half_inv_s2(j) * res2.row(j).head(b).array())
              .matrix();
    }
    for (Index c = 0; c < b; ++c) {
      auto col = lp.col(c);
      Index best = 0;
      const double m = col.maxCoeff(&best);
      col = (col.array() - m).exp();
      const double s = col.sum();
      col /= s;
      ll += m + std::log(s);
      weight_ += col;
      error_ += col.cwiseProduct(res2.col(c));
      double kept = 0.0;
      for (Index j = 0; j < k; ++j) {
        if (col(j) > cutoff || j == best) kept += col(j);
      }
      for (Index j = 0; j < k; ++j) {
        if (col(j) > cutoff || j == best) {
          members_[static_cast<std::size_t>(j)].sample.push_back(i0 + c);
          members_[static_cast<std::size_t>(j)].post.push_back(col(j) / kept);
        }
      }
    }
  }
  return {ll, ll + p.penalty};
}

std::pair<double, double> Trainer::partialEStep() {
  const Prepared p = prepare();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  VectorXd max_lp = VectorXd::Constant(n_, -kInf);
  MatrixXd zg, d;
  for (std::size_t j = 0; j < units_.size(); ++j) {
    Members& mem = members_[j];
    const Index m = static_cast<Index>(mem.sample.size());
    if (m == 0) continue;
    const Unit& u = units_[j];
    zg.resize(dt_ + dy_, m);
    for (Index c = 0; c < m; ++c) zg.col(c) = z_.col(mem.sample[static_cast<std::size_t>(c)]);
    d.noalias() = p.linv[j] * (zg.topRows(dx_).colwise() - u.mu);
    zg.bottomRows(dy_).noalias() -= u.w * zg.topRows(dt_);
    const Index jj = static_cast<Index>(j);
    for (Index c = 0; c < m; ++c) {
      const double v = p.constant(jj) - 0.5 * d.col(c).squaredNorm() -
                       p.half_inv_s2(jj) * zg.col(c).tail(dy_).squaredNorm();
      mem.post[static_cast<std::size_t>(c)] = v;
      double& mx = max_lp(mem.sample[static_cast<std::size_t>(c)]);
      mx = std::max(mx, v);
    }
  }
  VectorXd sum = VectorXd::Zero(n_);
  for (Members& mem : members_) {
    for (std::size_t c = 0; c < mem.sample.size(); ++c) {
      const Index i = mem.sample[c];
      mem.post[c] = std::exp(mem.post[c] - max_lp(i));
      sum(i) += mem.post[c];
    }
  }
  for (Members& mem : members_) {
    for (std::size_t c = 0; c < mem.sample.size(); ++c) mem.post[c] /= sum(mem.sample[c]);
  }
  const double ll = (max_lp.array() + sum.array().log()).sum();
  return {ll, ll + p.penalty};
}

// Exact maximizer of the expected complete-data log-likelihood plus the log priors, from the
// weighted moments G = sum_i r_i z_i z_i^T of z = [x; u; 1; y].
void Trainer::mStep() {
  const double ridge = spec_.ridge;
  const Index dz = dt_ + dy_;
  MatrixXd zg, g;
  for (std::size_t j = 0; j < units_.size(); ++j) {
    const Members& mem = members_[j];
    const Index m = static_cast<Index>(mem.sample.size());
    if (m == 0) continue;  // nothing to fit: keep the unit (a generalized EM step)
    zg.resize(dz, m);
    for (Index c = 0; c < m; ++c) {
      zg.col(c) = std::sqrt(mem.post[static_cast<std::size_t>(c)]) *
                  z_.col(mem.sample[static_cast<std::size_t>(c)]);
    }
    g.setZero(dz, dz);
    g.selfadjointView<Eigen::Lower>().rankUpdate(zg);
    g = g.selfadjointView<Eigen::Lower>();
    const double w = g(dt_ - 1, dt_ - 1);
    if (!(w > 0.0)) continue;
    Unit& u = units_[j];
    u.mu = g.block(0, dt_ - 1, dx_, 1) / w;
    const MatrixXd s = (g.topLeftCorner(dx_, dx_) - w * u.mu * u.mu.transpose()) / w;
    u.sigma = flooredCovariance(s, spec_.covariance_floor, spec_.max_condition);

    const MatrixXd gxx = g.topLeftCorner(dt_, dt_);
    const auto h = g.block(dt_, 0, dy_, dt_);  // sum r y xt^T
    MatrixXd reg = gxx;
    reg.diagonal().array() += ridge;
    u.w = reg.ldlt().solve(h.transpose()).transpose();
    // sum r |y - W xt|^2 = tr Syy - 2 tr(W h^T) + tr(W Gxx W^T)
    const double err = g.bottomRightCorner(dy_, dy_).trace() - 2.0 * u.w.cwiseProduct(h).sum() +
                       (u.w * gxx).cwiseProduct(u.w).sum();
    u.s2 = (std::max(err, 0.0) + ridge * (u.w.squaredNorm() + 1.0)) /
           (static_cast<double>(dy_) * w);
  }
}

// Splits unit k along the principal axis of Sigma: the halves of a Gaussian cut through its mean
// have means mu +- sqrt(2/pi) sd v and variance (1 - 2/pi) sd^2 along v. Both children keep W and
// sigma^2; by symmetry each takes half of the parent's posterior weight at the next E-step.
void Trainer::divide(std::size_t k) {
  Eigen::SelfAdjointEigenSolver<MatrixXd> eig(units_[k].sigma);
  const Index top = dx_ - 1;  // eigenvalues ascend
  const double lambda = eig.eigenvalues()(top);
  const VectorXd v = eig.eigenvectors().col(top);
  const double two_over_pi = 2.0 / 3.14159265358979323846;
  Unit child = units_[k];
  const VectorXd offset = std::sqrt(two_over_pi * lambda) * v;
  // The narrowed covariance stays within the floor, so the next phase starts from a model EM
  // may reach (its objective never drops below the division's).
  const MatrixXd sigma =
      flooredCovariance(units_[k].sigma - (two_over_pi * lambda) * (v * v.transpose()),
                        spec_.covariance_floor, spec_.max_condition);
  units_[k].mu += offset;
  units_[k].sigma = sigma;
  child.mu -= offset;
  child.sigma = sigma;
  units_.push_back(std::move(child));
}

// Needs weight_ and error_ of the current units (a full E-step).
bool Trainer::manipulate(bool allow_deletion, EmNGnetResult& out) {
  const std::size_t target = static_cast<std::size_t>(spec_.units);
  bool changed = false;
  std::vector<double> errors(error_.data(), error_.data() + error_.size());
  if (allow_deletion) {
    const double limit = spec_.deletion_threshold * static_cast<double>(n_);
    Index heaviest = 0;
    weight_.maxCoeff(&heaviest);
    std::vector<Unit> kept;
    std::vector<double> kept_errors;
    for (std::size_t j = 0; j < units_.size(); ++j) {
      const Index jj = static_cast<Index>(j);
      if (weight_(jj) >= limit || jj == heaviest) {
        kept.push_back(std::move(units_[j]));
        kept_errors.push_back(errors[j]);
      } else {
        ++out.deletions;
        changed = true;
      }
    }
    units_ = std::move(kept);
    errors = std::move(kept_errors);
  }
  if (units_.size() < target) {
    // At most a quarter of the units (at least one) per round, so each division is judged on a
    // re-converged model while large K is still reached in O(log K) rounds.
    const std::size_t splits = std::min(target - units_.size(), std::max<std::size_t>(1, units_.size() / 4));
    std::vector<std::size_t> order(units_.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return errors[a] > errors[b]; });
    for (std::size_t s = 0; s < splits; ++s) divide(order[s]);
    out.divisions += static_cast<int>(splits);
    changed = true;
  }
  return changed;
}

EmNGnetResult Trainer::run() {
  const int k0 = spec_.initial_units > 0 ? spec_.initial_units : spec_.units;
  initialize(k0);
  EmNGnetResult out;
  out.phase_begin.push_back(0);
  // log |Jacobian| of the standardization, to report the log-likelihood in the caller's units.
  const double shift = -static_cast<double>(n_) * (x_scale_.array().log().sum() +
                                                   static_cast<double>(dy_) * std::log(y_scale_));
  const bool always_full = spec_.weight_cutoff <= 0.0;
  int in_phase = 0;
  int since_full = 0;
  bool need_full = true;
  bool phase_start = true;
  double previous = 0.0;
  // A deletion at the full unit count followed by refilling divisions is a swap; it is kept only
  // if the re-converged objective beats the one before it (K, hence the priors, is the same).
  bool swap_pending = false;
  std::vector<Unit> before_swap;
  double before_swap_objective = 0.0;
  auto record = [&](std::pair<double, double> v) {
    out.log_likelihood.push_back(v.first + shift);
    out.objective.push_back(v.second + shift);
    return v.second;
  };
  while (true) {
    const bool full = need_full || always_full || since_full >= kRefresh;
    const double objective = record(full ? fullEStep() : partialEStep());
    need_full = false;
    if (full) since_full = 0;
    const bool converged =
        !phase_start &&
        std::abs(objective - previous) <= spec_.tolerance * std::max(std::abs(objective), 1.0);
    previous = objective;
    phase_start = false;
    const bool budget_left = out.iterations < spec_.max_iterations;
    if (!budget_left || converged || in_phase >= spec_.phase_iterations) {
      if (!full) {
        need_full = true;  // decide on exact posteriors of the same parameters
        continue;
      }
      if (!budget_left) {
        // Out of iterations: only make up the unit count, then evaluate once more.
        while (units_.size() < static_cast<std::size_t>(spec_.units) && manipulate(false, out)) {
          out.phase_begin.push_back(out.log_likelihood.size());
          record(fullEStep());
        }
        break;
      }
      if (swap_pending) {
        swap_pending = false;
        if (objective <= before_swap_objective) {
          // The swap did not pay off: restore the model from before it and stop.
          units_ = std::move(before_swap);
          ++out.undone_swaps;
          out.phase_begin.push_back(out.log_likelihood.size());
          record(fullEStep());
          break;
        }
      }
      const bool at_target = units_.size() == static_cast<std::size_t>(spec_.units);
      if (at_target) before_swap = units_;
      if (manipulate(true, out)) {
        if (at_target) {
          swap_pending = true;
          before_swap_objective = objective;
        }
        out.phase_begin.push_back(out.log_likelihood.size());
        need_full = true;
        phase_start = true;
        in_phase = 0;
        continue;  // evaluate the manipulated model before the next M-step
      }
      if (converged) break;
      in_phase = 0;
    }
    mStep();
    ++out.iterations;
    ++in_phase;
    ++since_full;
  }
  return finish(std::move(out));
}

EmNGnetResult Trainer::finish(EmNGnetResult out) const {
  const Index k = static_cast<Index>(units_.size());
  out.weight = weight_;
  out.sigma2.resize(k);
  out.bfs.clear();
  out.W.clear();
  // xt_std = T xt with T = [diag(1/s) 0 -m/s; 0 diag(1/s_u) -m_u/s_u; 0 0 1].
  MatrixXd t = MatrixXd::Zero(dt_, dt_);
  for (Index d = 0; d < dx_; ++d) {
    t(d, d) = 1.0 / x_scale_(d);
    t(d, dt_ - 1) = -x_mean_(d) / x_scale_(d);
  }
  for (Index d = 0; d < du_; ++d) {
    t(dx_ + d, dx_ + d) = 1.0 / u_scale_(d);
    t(dx_ + d, dt_ - 1) = -u_mean_(d) / u_scale_(d);
  }
  t(dt_ - 1, dt_ - 1) = 1.0;
  for (Index j = 0; j < k; ++j) {
    const Unit& u = units_[static_cast<std::size_t>(j)];
    Gaussian g;
    g.mu = x_mean_ + x_scale_.cwiseProduct(u.mu);
    g.sigma = x_scale_.asDiagonal() * u.sigma * x_scale_.asDiagonal();
    g.sigma = 0.5 * (g.sigma + g.sigma.transpose());
    out.bfs.push_back(std::move(g));
    MatrixXd w = y_scale_ * u.w * t;
    w.col(dt_ - 1) += y_mean_;
    out.W.push_back(std::move(w));
    out.sigma2(j) = u.s2 * y_scale_ * y_scale_;
  }
  return out;
}

}  // namespace

EmNGnetResult trainEmNGnet(const EmNGnetData& data, const EmNGnetSpec& spec,
                           const UniformSource& uniform) {
  validateInput(data, spec, uniform);
  Trainer trainer(data, spec, uniform);
  return trainer.run();
}

Eigen::VectorXd predict(const EmNGnetResult& model, const Eigen::VectorXd& x,
                        const Eigen::VectorXd& u) {
  const std::size_t k = model.bfs.size();
  if (k == 0 || model.W.size() != k) throw std::invalid_argument("predict: empty or broken model");
  const Index dx = model.bfs.front().mu.size();
  const Index dt = model.W.front().cols();
  if (x.size() != dx) throw std::invalid_argument("predict: x has the wrong dimension");
  if (u.size() != dt - dx - 1) throw std::invalid_argument("predict: u has the wrong dimension");
  VectorXd xt(dt);
  xt << x, u, 1.0;
  VectorXd log_g(static_cast<Index>(k));
  for (std::size_t j = 0; j < k; ++j) {
    const Eigen::LLT<MatrixXd> llt(model.bfs[j].sigma);
    if (llt.info() != Eigen::Success) {
      throw std::invalid_argument("predict: covariance " + std::to_string(j) +
                                  " is not positive definite");
    }
    const VectorXd z = llt.matrixL().solve(x - model.bfs[j].mu);
    log_g(static_cast<Index>(j)) =
        -llt.matrixLLT().diagonal().array().log().sum() - 0.5 * z.squaredNorm();
  }
  const VectorXd phi = (log_g.array() - log_g.maxCoeff()).exp();
  VectorXd y = VectorXd::Zero(model.W.front().rows());
  for (std::size_t j = 0; j < k; ++j) y += phi(static_cast<Index>(j)) * (model.W[j] * xt);
  return y / phi.sum();
}

}  // namespace skygraph::bf
