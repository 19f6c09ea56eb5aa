#pragma once

#include <Eigen/Core>

namespace skygraph::action {

// Maze2D's radial action set R_N of eq. 4.18: N_dir fixed directions, each a constant command
// held for T_R (eq. 4.19).
class RadialActions {
 public:
  // Throws std::invalid_argument for N_dir < 1, u_max < 0 or T_R <= 0.
  explicit RadialActions(int N_dir, double u_max = 0.03, double T_R = 0.1);

  Eigen::Index size() const { return N_dir_; }
  double u_max() const { return u_max_; }
  double duration() const { return T_R_; }

  // dir_a = (-sin(a dphi), cos(a dphi)), exact at multiples of a quarter turn. Throws
  // std::out_of_range outside [0, N_dir).
  Eigen::Vector2d dir(Eigen::Index a) const;
  // Eq. 4.19: u~ = u_max dir_a during [t_n, t_n + T_R).
  Eigen::Vector2d command(Eigen::Index a) const { return u_max_ * dir(a); }

 private:
  int N_dir_;
  double u_max_;
  double T_R_;
};

// The wire-fitting baseline WF_N of eq. 4.20: wire i starts at U_i = dir_i and commands
// u~ = u_max U_i for T_WF.
//
// Section 2.2.2 only says each U_i "is constrained around the corresponding point on the Grid",
// with no size. The region chosen here is dir_i's Voronoi cell inside the input limit: the
// sector of half-angle dphi / 2 around dir_i, cut to |U_i| <= 1 because u_max is the maximum
// norm of an input (eq. 4.19). The cells tile the disk, so the wires never trade places, and
// every command stays within u_max. U_i is moved to the nearest point of that region.
class RadialWireFitting {
 public:
  // Throws as RadialActions does.
  explicit RadialWireFitting(int N_dir, double u_max = 0.03, double T_WF = 0.1);

  Eigen::Index size() const { return grid_.size(); }
  double duration() const { return grid_.duration(); }
  double sector_half_angle() const;

  Eigen::Vector2d initialWire(Eigen::Index i) const { return grid_.dir(i); }
  // U_i must be finite. Throws std::invalid_argument unless U_i has size 2.
  void constrain(Eigen::Index i, Eigen::Ref<Eigen::VectorXd> U_i) const;
  // Eq. 4.20 with u(x_n) the selected wire's U_i.
  Eigen::Vector2d command(const Eigen::Vector2d& u) const { return grid_.u_max() * u; }

 private:
  RadialActions grid_;
};

}  // namespace skygraph::action
