#include "nodes/action/grid_node.h"

#include <stdexcept>

namespace skygraph {

std::vector<ConfigProblem> JointDisplacementExecutor::configure() {
  if (n_grid() % 2 == 0)
    return {{"n_grid", "must be odd: the levels of eq. 4.27 are symmetric around 0"}};
  if (cp().size() && cd().size() && cp().rows() != cd().rows())
    return {{"cd", "has " + std::to_string(cd().rows()) + " rows, cp has " +
                       std::to_string(cp().rows())}};
  return {};
}

void JointDisplacementExecutor::reset() {
  const Eigen::Index dx = state.get().size();
  Cp_ = cp().size() ? cp() : Eigen::MatrixXd::Identity(dx, dx);
  Cd_ = cd().size() ? cd() : Eigen::MatrixXd::Zero(Cp_.rows(), dx);
  if (Cp_.cols() != dx || Cd_.cols() != dx)
    fail("cp and cd need " + std::to_string(dx) + " columns, one per state element");
  try {
    grid_.emplace(static_cast<int>(Cp_.rows()), n_grid(), dphi(), duration());
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  size_ = static_cast<int>(grid_->size());
  dq_ = Eigen::VectorXd::Zero(Cp_.rows());
  q_ = dq_;
}

void JointDisplacementExecutor::startWith(const Eigen::VectorXd& dq) {
  dq_ = dq;
  begin();
}

void JointDisplacementExecutor::commandAt(double, double, Eigen::VectorXd& u) {
  const Eigen::VectorXd& x = state.get();
  if (controller() == "target") {
    q_.noalias() = Cp_ * x;
    u = q_ + dq_;  // eq. 4.28
  } else {
    // Eq. 4.29 with q^d - C_p(x) = dq by eq. 4.28.
    u.noalias() = kp() * dq_ - kd() * (Cd_ * x);
  }
}

void GridActionsNode::onExecute(const ActionIndex& a) {
  if (a.value < 0 || a.value >= size_)
    fail("action " + std::to_string(a.value) + " is outside 0.." + std::to_string(size_ - 1));
  startWith(grid_->dq(a.value));
}

void GridWiresNode::reset() {
  JointDisplacementExecutor::reset();
  wire_set_.count = size_;
  wire_set_.dimension = grid_->N_D();
  wire_set_.initialize = [this](int i, Eigen::Ref<Eigen::VectorXd> U) { grid_->dq(i, U); };
  if (!constrain_wires()) {
    wire_set_.constrain = nullptr;
    return;
  }
  // The grid spans +-(N_grid - 1)/2 dphi per joint: that half-width is 1 in wire_radius's units.
  const double radius = wire_radius() * 0.5 * (n_grid() - 1) * dphi();
  wire_set_.constrain = [this, radius](int i, Eigen::Ref<Eigen::VectorXd> U) {
    Eigen::VectorXd centre(U.size());
    grid_->dq(i, centre);
    const double d = (U - centre).norm();
    if (d > radius) U = centre + (radius / d) * (U - centre);
  };
}

void GridWiresNode::onExecute(const Eigen::VectorXd& U) {
  if (U.size() != grid_->N_D())
    fail("U has " + std::to_string(U.size()) + " elements, not " + std::to_string(grid_->N_D()));
  startWith(U);
}

}  // namespace skygraph
