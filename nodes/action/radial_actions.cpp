#include "nodes/action/radial_actions.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace skygraph::action {

RadialActions::RadialActions(int N_dir, double u_max, double T_R)
    : N_dir_(N_dir), u_max_(u_max), T_R_(T_R) {
  if (N_dir_ < 1) throw std::invalid_argument("radial action set needs N_dir >= 1");
  if (!(u_max_ >= 0.0) || !std::isfinite(u_max_)) {
    throw std::invalid_argument("u_max must be non-negative and finite");
  }
  if (!(T_R_ > 0.0) || !std::isfinite(T_R_)) {
    throw std::invalid_argument("action duration must be positive and finite");
  }
}

Eigen::Vector2d RadialActions::dir(Eigen::Index a) const {
  if (a < 0 || a >= N_dir_) {
    throw std::out_of_range("radial action " + std::to_string(a) + " outside [0, " +
                            std::to_string(N_dir_) + ")");
  }
  // a dphi = j pi/2 + psi with psi in [0, pi/2): the quarter turns are applied by swapping and
  // negating, so the axis directions come out exact instead of with 1e-16 residues.
  const long long four_a = 4LL * a;
  const long long j = four_a / N_dir_;
  const long long r = four_a - j * N_dir_;
  const double psi = 0.5 * std::numbers::pi * static_cast<double>(r) / N_dir_;
  const double s = std::sin(psi);
  const double c = std::cos(psi);
  double sin_a = s;
  double cos_a = c;
  switch (j) {
    case 1:
      sin_a = c;
      cos_a = -s;
      break;
    case 2:
      sin_a = -s;
      cos_a = -c;
      break;
    case 3:
      sin_a = -c;
      cos_a = s;
      break;
    default:
      break;
  }
  return {-sin_a, cos_a};  // eq. 4.18
}

RadialWireFitting::RadialWireFitting(int N_dir, double u_max, double T_WF)
    : grid_(N_dir, u_max, T_WF) {}

double RadialWireFitting::sector_half_angle() const {
  return std::numbers::pi / static_cast<double>(grid_.size());
}

void RadialWireFitting::constrain(Eigen::Index i, Eigen::Ref<Eigen::VectorXd> U_i) const {
  if (U_i.size() != 2) {
    throw std::invalid_argument("WF_N: U_i has size " + std::to_string(U_i.size()) +
                                ", expected 2");
  }
  const Eigen::Vector2d e = grid_.dir(i);
  const Eigen::Vector2d n(-e.y(), e.x());
  double along = U_i.dot(e);
  double across = U_i.dot(n);

  // One direction owns the whole disk; for N_dir >= 2 the sector is convex, so the nearest
  // point of an outside U_i is on the nearer edge ray, or the apex if it points away from both.
  const double alpha = sector_half_angle();
  if (grid_.size() > 1 && std::abs(std::atan2(across, along)) > alpha) {
    const double edge_along = std::cos(alpha);
    const double edge_across = std::copysign(std::sin(alpha), across);
    const double t = std::max(along * edge_along + across * edge_across, 0.0);
    along = t * edge_along;
    across = t * edge_across;
  }
  // Cutting the norm after the cone projection gives the projection onto their intersection,
  // since the disk is centered at the cone's apex.
  const double norm = std::hypot(along, across);
  if (norm > 1.0) {
    along /= norm;
    across /= norm;
  }
  U_i = along * e + across * n;
}

}  // namespace skygraph::action
