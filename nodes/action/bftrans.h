#pragma once

#include <Eigen/Core>
#include <vector>

#include "nodes/bf/ngnet.h"

namespace skygraph::action {

// The action converter of section 4.2 (algorithm 1): an action u_n = (g, q_trg) becomes a cubic
// reference trajectory in Q, cut short where the state reaches the nearest BF.
// C_p(x) = Cp_hat x is linear, as footnote 3 assumes to carry Sigma_k into Q.
class BFTrans {
 public:
  // Cp_hat and Cd_hat are dim(Q) x dim(X). C_d is kept for the low-level controller; the boundary
  // conditions of eq. 4.2 do not use it. Throws std::invalid_argument on an empty or invalid BF
  // set, mismatched or non-finite matrices, or F_abbrev <= 0.
  BFTrans(const std::vector<bf::Gaussian>& bfs, Eigen::MatrixXd Cp_hat, Eigen::MatrixXd Cd_hat,
          double F_abbrev = 1.0);

  Eigen::Index size() const { return d_n_.size(); }
  Eigen::Index stateDimension() const { return Cp_hat_.cols(); }
  Eigen::Index qDimension() const { return Cp_hat_.rows(); }
  const Eigen::MatrixXd& Cp_hat() const { return Cp_hat_; }
  const Eigen::MatrixXd& Cd_hat() const { return Cd_hat_; }
  double F_abbrev() const { return F_abbrev_; }

  // C_p(mu_k): DCOB's targets and WF-DCOB's constraint centers.
  const Eigen::VectorXd& q_center(Eigen::Index k) const { return q_centers_[k]; }
  // Eqs. 4.4-4.6. With a single BF there is no neighbour, so d_n(1) = d_min_1.
  const Eigen::VectorXd& d_n() const { return d_n_; }

  // Steps 1-3 of algorithm 1 at x_n with the BF outputs phi = phi(x_n). The trajectory and T_n
  // stay fixed until the next start(). Throws std::invalid_argument for g <= 0, non-finite
  // input or wrong sizes. Does not allocate.
  void start(const Eigen::Ref<const Eigen::VectorXd>& x_n,
             const Eigen::Ref<const Eigen::VectorXd>& phi, double g,
             const Eigen::Ref<const Eigen::VectorXd>& q_trg);

  double T_f() const { return T_f_; }
  double D_n() const { return D_n_; }
  double T_n() const { return T_n_; }
  double duration() const { return T_n_; }

  // q^d(t_n + t_a) of eq. 4.1; t_a is clamped to [0, T_f], so past T_f the reference rests at
  // q_trg. Throws std::logic_error before the first start(). Does not allocate.
  const Eigen::VectorXd& reference(double t_a);
  // The same into a caller's vector of size dim(Q).
  void reference(double t_a, Eigen::Ref<Eigen::VectorXd> q_d) const;

  // Meant to be asked after each control step, with t_a the time elapsed since t_n: an action
  // therefore always runs at least one step, which is how T_n = 0 (q_trg == C_p(x_n), so
  // T_f = 0) still ends. A tolerance of 1e-9 s keeps summed control steps from overshooting T_n.
  bool finished(double t_a) const;

 private:
  Eigen::MatrixXd Cp_hat_;
  Eigen::MatrixXd Cd_hat_;
  double F_abbrev_;
  std::vector<Eigen::VectorXd> q_centers_;
  Eigen::VectorXd d_n_;

  bool started_ = false;
  double T_f_ = 0.0;
  double D_n_ = 0.0;
  double T_n_ = 0.0;
  // Coefficients of eq. 4.1.
  Eigen::VectorXd c0_, c1_, c2_, c3_;
  Eigen::VectorXd q_d_;
};

// Maze2D's Ctrl, eq. 4.14: the command is the displacement to the next reference point.
class DisplacementController {
 public:
  explicit DisplacementController(Eigen::MatrixXd Cp_hat);

  // u = q^d(t + dt) - C_p(x(t)). Does not allocate.
  void command(const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& q_d_next,
               Eigen::Ref<Eigen::VectorXd> u) const;

 private:
  Eigen::MatrixXd Cp_hat_;
};

// The humanoid's PD Ctrl, eqs. 4.23 and 4.29, with scalar gains as in section 4.5.2.
class PDController {
 public:
  PDController(const Eigen::MatrixXd& Cp_hat, const Eigen::MatrixXd& Cd_hat, double K_p,
               double K_d);

  // u = K_p (q^d - C_p(x)) - K_d C_d(x). Does not allocate.
  void command(const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& q_d, Eigen::Ref<Eigen::VectorXd> u) const;

 private:
  double K_p_;
  // The gains folded into the matrices so a command is two matrix-vector products.
  Eigen::MatrixXd Kp_Cp_;
  Eigen::MatrixXd Kd_Cd_;
};

}  // namespace skygraph::action
