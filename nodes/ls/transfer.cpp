#include "nodes/ls/transfer.h"

#include <Eigen/QR>
#include <stdexcept>

namespace skygraph::ls {

namespace {

Eigen::MatrixXd pinv(const Eigen::MatrixXd& A) {
  return Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(A).pseudoInverse();
}

}  // namespace

WirePolicy accelerate(const WirePolicy& src, double f_accel) {
  if (!(f_accel > 0.0 && f_accel < 1.0))
    throw std::invalid_argument("f_accel must be in (0, 1)");
  WirePolicy out = src;
  for (auto& U : out.U) {
    if (U.size() < 1) throw std::invalid_argument("a wire's U_i is empty");
    U[0] *= f_accel;
  }
  return out;
}

std::vector<action::IntervalRange> accelerate(const std::vector<action::IntervalRange>& I_R,
                                              double f_accel) {
  if (!(f_accel > 0.0 && f_accel < 1.0))
    throw std::invalid_argument("f_accel must be in (0, 1)");
  std::vector<action::IntervalRange> out = I_R;
  for (auto& r : out) {
    r.g_s *= f_accel;
    r.g_e *= f_accel;
  }
  return out;
}

bool freeable(const Eigen::MatrixXd& C_src, const Eigen::MatrixXd& C_dest) {
  if (C_src.rows() != C_dest.rows() || C_dest.cols() <= C_src.cols()) return false;
  const Eigen::MatrixXd back = C_dest * pinv(C_dest) * C_src;
  return (back - C_src).norm() <= 1e-9 * std::max(1.0, C_src.norm());
}

std::vector<FreeingDirection> freeingDirections(
    const std::vector<std::pair<std::string, Eigen::MatrixXd>>& couplings) {
  std::vector<FreeingDirection> out;
  for (const auto& [src, C_src] : couplings)
    for (const auto& [dest, C_dest] : couplings)
      if (src != dest && freeable(C_src, C_dest)) out.push_back({src, dest});
  return out;
}

Eigen::MatrixXd commandFreeing(const Eigen::MatrixXd& C_src, const Eigen::MatrixXd& C_dest) {
  if (C_src.rows() != C_dest.rows())
    throw std::invalid_argument("the couplings drive different whole-body command spaces");
  return pinv(C_dest) * C_src;
}

Eigen::MatrixXd stateFreeing(const Eigen::MatrixXd& C_X_dest, const Eigen::MatrixXd& E_src) {
  if (C_X_dest.cols() != E_src.rows())
    throw std::invalid_argument("the state reduction and expansion differ in whole-state size");
  return C_X_dest * E_src;
}

std::vector<bf::Gaussian> freeBFs(const std::vector<bf::Gaussian>& src, const Eigen::MatrixXd& D_X,
                                  const Eigen::MatrixXd& freed_sigma) {
  const Eigen::Index n = D_X.rows();
  if (freed_sigma.rows() != n || freed_sigma.cols() != n)
    throw std::invalid_argument("the freed directions' covariance is not " + std::to_string(n) +
                                " x " + std::to_string(n));
  const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n, n) - D_X * pinv(D_X);
  const Eigen::MatrixXd freed = P * freed_sigma * P.transpose();
  std::vector<bf::Gaussian> out;
  out.reserve(src.size());
  for (const auto& g : src) {
    if (g.mu.size() != D_X.cols() || g.sigma.rows() != D_X.cols())
      throw std::invalid_argument("a source BF is not of the freeing's source dimension");
    bf::Gaussian h;
    h.mu = D_X * g.mu;
    h.sigma = D_X * g.sigma * D_X.transpose() + freed;
    h.sigma = 0.5 * (h.sigma + h.sigma.transpose()).eval();  // exactly symmetric for the NGnet
    out.push_back(std::move(h));
  }
  return out;
}

WirePolicy freeWires(const WirePolicy& src, const Eigen::MatrixXd& D_U) {
  WirePolicy out;
  out.theta = src.theta;
  out.U.reserve(src.U.size());
  for (const auto& U : src.U) {
    if (U.size() != 1 + D_U.cols())
      throw std::invalid_argument("a wire's U_i is not (g, q_trg) of the source's dimension");
    Eigen::VectorXd V(1 + D_U.rows());
    V[0] = U[0];
    V.tail(D_U.rows()) = D_U * U.tail(D_U.cols());
    out.U.push_back(std::move(V));
  }
  return out;
}

}  // namespace skygraph::ls
