#include "nodes/action/bftrans.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace skygraph::action {
namespace {

constexpr double kTimeTolerance = 1e-9;

void requireShape(const Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols,
                  const char* name) {
  if (m.rows() != rows || m.cols() != cols) {
    throw std::invalid_argument(std::string(name) + " is " + std::to_string(m.rows()) + "x" +
                                std::to_string(m.cols()) + ", expected " + std::to_string(rows) +
                                "x" + std::to_string(cols));
  }
  if (!m.allFinite()) throw std::invalid_argument(std::string(name) + " has a non-finite entry");
}

void requireVector(const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Index size,
                   const char* name) {
  if (v.size() != size) {
    throw std::invalid_argument(std::string(name) + " has size " + std::to_string(v.size()) +
                                ", expected " + std::to_string(size));
  }
  if (!v.allFinite()) throw std::invalid_argument(std::string(name) + " has a non-finite entry");
}

// d_min_k of eq. 4.5 for NGnet: sqrt of the largest eigenvalue of Sigma_k^Q (footnote 3).
double d_min(const Eigen::MatrixXd& Cp_hat, const Eigen::MatrixXd& sigma) {
  const Eigen::MatrixXd sigma_q = Cp_hat * sigma * Cp_hat.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sigma_q, Eigen::EigenvaluesOnly);
  // Rounding can leave a rank-deficient Sigma^Q with a tiny negative eigenvalue.
  return std::sqrt(std::max(eig.eigenvalues().maxCoeff(), 0.0));
}

}  // namespace

BFTrans::BFTrans(const std::vector<bf::Gaussian>& bfs, Eigen::MatrixXd Cp_hat,
                 Eigen::MatrixXd Cd_hat, double F_abbrev)
    : Cp_hat_(std::move(Cp_hat)), Cd_hat_(std::move(Cd_hat)), F_abbrev_(F_abbrev) {
  if (bfs.empty()) throw std::invalid_argument("BFTrans needs at least one BF");
  const auto problems = bf::validate(bfs);
  if (!problems.empty()) {
    std::string message = "BFTrans: invalid BF set";
    for (const auto& p : problems) message += "; " + p;
    throw std::invalid_argument(message);
  }
  const Eigen::Index dim_x = bfs.front().mu.size();
  if (Cp_hat_.rows() < 1) throw std::invalid_argument("Cp_hat has no rows: Q is empty");
  requireShape(Cp_hat_, Cp_hat_.rows(), dim_x, "Cp_hat");
  requireShape(Cd_hat_, Cp_hat_.rows(), dim_x, "Cd_hat");
  if (!(F_abbrev_ > 0.0) || !std::isfinite(F_abbrev_)) {
    throw std::invalid_argument("F_abbrev must be positive and finite");
  }

  const auto K = static_cast<Eigen::Index>(bfs.size());
  q_centers_.reserve(bfs.size());
  for (const auto& b : bfs) q_centers_.push_back(Cp_hat_ * b.mu);

  // Eqs. 4.4-4.5; O(|K|^2) once, since the BFs are fixed (section 4.6.2).
  d_n_.resize(K);
  for (Eigen::Index k = 0; k < K; ++k) {
    double nearest = std::numeric_limits<double>::infinity();
    for (Eigen::Index k2 = 0; k2 < K; ++k2) {
      if (k2 == k) continue;
      nearest = std::min(nearest, (q_centers_[k2] - q_centers_[k]).lpNorm<Eigen::Infinity>());
    }
    const double dmin = d_min(Cp_hat_, bfs[k].sigma);
    d_n_(k) = K > 1 ? std::max(nearest, dmin) : dmin;
  }

  const Eigen::Index dim_q = Cp_hat_.rows();
  c0_ = Eigen::VectorXd::Zero(dim_q);
  c1_ = Eigen::VectorXd::Zero(dim_q);
  c2_ = Eigen::VectorXd::Zero(dim_q);
  c3_ = Eigen::VectorXd::Zero(dim_q);
  q_d_ = Eigen::VectorXd::Zero(dim_q);
}

void BFTrans::start(const Eigen::Ref<const Eigen::VectorXd>& x_n,
                    const Eigen::Ref<const Eigen::VectorXd>& phi, double g,
                    const Eigen::Ref<const Eigen::VectorXd>& q_trg) {
  if (!(g > 0.0) || !std::isfinite(g)) {
    throw std::invalid_argument("interval factor g must be positive and finite");
  }
  requireVector(x_n, stateDimension(), "x_n");
  requireVector(phi, size(), "phi");
  requireVector(q_trg, qDimension(), "q_trg");

  // c1_ holds the displacement q_trg - C_p(x_n) until the coefficients are formed.
  c0_.noalias() = Cp_hat_ * x_n;
  c1_ = q_trg - c0_;
  const double distance = c1_.lpNorm<Eigen::Infinity>();

  T_f_ = g * distance;  // eq. 4.3

  // Eqs. 4.1-4.2: with s = t_a / T_f, q^d = C_p(x_n) + (q_trg - C_p(x_n)) (3s - 3s^2 + s^3),
  // the cubic with zero velocity and acceleration at T_f.
  if (T_f_ > 0.0) {
    c3_ = c1_ / (T_f_ * T_f_ * T_f_);
    c2_ = c1_ * (-3.0 / (T_f_ * T_f_));
    c1_ *= 3.0 / T_f_;
  } else {
    c1_.setZero();
    c2_.setZero();
    c3_.setZero();
  }

  D_n_ = d_n_.dot(phi);  // eq. 4.7

  // Eq. 4.8. The clamp keeps 0 <= T_n <= T_f (section 4.2.4) also for F_abbrev > 1.
  if (distance > 0.0 && D_n_ < distance) {
    T_n_ = std::clamp(F_abbrev_ * D_n_ / distance * T_f_, 0.0, T_f_);
  } else {
    T_n_ = T_f_;
  }

  started_ = true;
}

void BFTrans::reference(double t_a, Eigen::Ref<Eigen::VectorXd> q_d) const {
  if (!started_) throw std::logic_error("BFTrans::reference before start");
  if (q_d.size() != qDimension()) {
    throw std::invalid_argument("BFTrans::reference: output has size " +
                                std::to_string(q_d.size()) + ", expected " +
                                std::to_string(qDimension()));
  }
  const double t = std::clamp(t_a, 0.0, T_f_);
  q_d = c0_ + t * (c1_ + t * (c2_ + t * c3_));  // eq. 4.1 in Horner form
}

const Eigen::VectorXd& BFTrans::reference(double t_a) {
  reference(t_a, q_d_);
  return q_d_;
}

bool BFTrans::finished(double t_a) const {
  return t_a >= T_n_ - kTimeTolerance;
}

DisplacementController::DisplacementController(Eigen::MatrixXd Cp_hat)
    : Cp_hat_(std::move(Cp_hat)) {
  if (!Cp_hat_.allFinite()) throw std::invalid_argument("Cp_hat has a non-finite entry");
}

void DisplacementController::command(const Eigen::Ref<const Eigen::VectorXd>& x,
                                     const Eigen::Ref<const Eigen::VectorXd>& q_d_next,
                                     Eigen::Ref<Eigen::VectorXd> u) const {
  if (x.size() != Cp_hat_.cols() || q_d_next.size() != Cp_hat_.rows() ||
      u.size() != Cp_hat_.rows()) {
    throw std::invalid_argument("DisplacementController::command: size mismatch");
  }
  u = q_d_next;
  u.noalias() -= Cp_hat_ * x;
}

PDController::PDController(const Eigen::MatrixXd& Cp_hat, const Eigen::MatrixXd& Cd_hat, double K_p,
                           double K_d)
    : K_p_(K_p), Kp_Cp_(K_p * Cp_hat), Kd_Cd_(K_d * Cd_hat) {
  requireShape(Cd_hat, Cp_hat.rows(), Cp_hat.cols(), "Cd_hat");
  if (!Kp_Cp_.allFinite() || !Kd_Cd_.allFinite() || !std::isfinite(K_p) || !std::isfinite(K_d)) {
    throw std::invalid_argument("PDController: gains and matrices must be finite");
  }
}

void PDController::command(const Eigen::Ref<const Eigen::VectorXd>& x,
                           const Eigen::Ref<const Eigen::VectorXd>& q_d,
                           Eigen::Ref<Eigen::VectorXd> u) const {
  if (x.size() != Kp_Cp_.cols() || q_d.size() != Kp_Cp_.rows() || u.size() != Kp_Cp_.rows()) {
    throw std::invalid_argument("PDController::command: size mismatch");
  }
  u = K_p_ * q_d;
  u.noalias() -= Kp_Cp_ * x;
  u.noalias() -= Kd_Cd_ * x;
}

}  // namespace skygraph::action
