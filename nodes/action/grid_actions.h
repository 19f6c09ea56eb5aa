#pragma once

#include <Eigen/Core>
#include <numbers>

namespace skygraph::action {

// The humanoid's grid action set A_G of eq. 4.27: every combination of N_grid displacement
// levels {0, +-dphi, ..., +-(N_grid - 1)/2 dphi} over N_D joints, held for T_G. Action a lists
// the levels in ascending order with the first joint fastest, like bf::gridAllocation.
// The command is eq. 4.29 through PDController with the reference of eq. 4.28.
class GridActions {
 public:
  // Throws std::invalid_argument for N_D < 1, an even or non-positive N_grid, a non-finite
  // dphi, T_G <= 0, or N_grid^N_D beyond Eigen::Index.
  GridActions(int N_D, int N_grid, double dphi = std::numbers::pi / 12.0, double T_G = 0.1);

  Eigen::Index size() const { return size_; }
  int N_D() const { return N_D_; }
  int N_grid() const { return N_grid_; }
  double dphi() const { return dphi_; }
  double duration() const { return T_G_; }

  // Delta q of action a. Throw std::out_of_range outside [0, size()).
  Eigen::VectorXd dq(Eigen::Index a) const;
  void dq(Eigen::Index a, Eigen::Ref<Eigen::VectorXd> out) const;

  // Eq. 4.28: q^d = C_p(x(t)) + Delta q, re-evaluated at every control step; q_d may alias q.
  // Does not allocate.
  void reference(Eigen::Index a, const Eigen::Ref<const Eigen::VectorXd>& q,
                 Eigen::Ref<Eigen::VectorXd> q_d) const;

 private:
  void checkAction(Eigen::Index a, Eigen::Index out_size) const;

  int N_D_;
  int N_grid_;
  double dphi_;
  double T_G_;
  Eigen::Index size_;
};

}  // namespace skygraph::action
