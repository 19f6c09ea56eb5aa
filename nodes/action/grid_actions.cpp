#include "nodes/action/grid_actions.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace skygraph::action {

GridActions::GridActions(int N_D, int N_grid, double dphi, double T_G)
    : N_D_(N_D), N_grid_(N_grid), dphi_(dphi), T_G_(T_G), size_(1) {
  if (N_D_ < 1) throw std::invalid_argument("grid action set needs N_D >= 1");
  // Eq. 4.27's levels are symmetric around 0, which only an odd count allows.
  if (N_grid_ < 1 || N_grid_ % 2 == 0) {
    throw std::invalid_argument("N_grid must be odd and positive, got " + std::to_string(N_grid));
  }
  if (!std::isfinite(dphi_)) throw std::invalid_argument("dphi must be finite");
  if (!(T_G_ > 0.0) || !std::isfinite(T_G_)) {
    throw std::invalid_argument("action duration must be positive and finite");
  }
  for (int d = 0; d < N_D_; ++d) {
    if (size_ > std::numeric_limits<Eigen::Index>::max() / N_grid_) {
      throw std::invalid_argument("N_grid^N_D overflows the action index");
    }
    size_ *= N_grid_;
  }
}

Eigen::VectorXd GridActions::dq(Eigen::Index a) const {
  Eigen::VectorXd out(N_D_);
  dq(a, out);
  return out;
}

void GridActions::checkAction(Eigen::Index a, Eigen::Index out_size) const {
  if (a < 0 || a >= size_) {
    throw std::out_of_range("grid action " + std::to_string(a) + " outside [0, " +
                            std::to_string(size_) + ")");
  }
  if (out_size != N_D_) {
    throw std::invalid_argument("grid action: vector has size " + std::to_string(out_size) +
                                ", expected N_D = " + std::to_string(N_D_));
  }
}

void GridActions::dq(Eigen::Index a, Eigen::Ref<Eigen::VectorXd> out) const {
  checkAction(a, out.size());
  const int half = (N_grid_ - 1) / 2;
  for (int d = 0; d < N_D_; ++d, a /= N_grid_) {
    out(d) = static_cast<double>(a % N_grid_ - half) * dphi_;  // eq. 4.27
  }
}

void GridActions::reference(Eigen::Index a, const Eigen::Ref<const Eigen::VectorXd>& q,
                            Eigen::Ref<Eigen::VectorXd> q_d) const {
  checkAction(a, q.size());
  checkAction(a, q_d.size());
  const int half = (N_grid_ - 1) / 2;
  // Element by element, so q_d may be the very vector q.
  for (int d = 0; d < N_D_; ++d, a /= N_grid_) {
    q_d(d) = q(d) + static_cast<double>(a % N_grid_ - half) * dphi_;  // eq. 4.28
  }
}

}  // namespace skygraph::action
