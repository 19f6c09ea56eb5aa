#include "nodes/action/radial_node.h"

namespace skygraph {

void RadialActionsNode::reset() {
  set_.emplace(directions(), u_max(), duration());
  size_ = directions();
}

void RadialActionsNode::onExecute(const ActionIndex& a) {
  if (a.value < 0 || a.value >= size_)
    fail("action " + std::to_string(a.value) + " is outside 0.." + std::to_string(size_ - 1));
  current_ = set_->command(a.value);
  begin();
}

void RadialWiresNode::reset() {
  set_.emplace(directions(), u_max(), duration());
  size_ = directions();
  wire_set_.count = size_;
  wire_set_.dimension = 2;
  wire_set_.initialize = [this](int i, Eigen::Ref<Eigen::VectorXd> U) { U = set_->initialWire(i); };
  wire_set_.constrain = [this](int i, Eigen::Ref<Eigen::VectorXd> U) { set_->constrain(i, U); };
}

void RadialWiresNode::onExecute(const Eigen::VectorXd& U) {
  if (U.size() != 2) fail("U has " + std::to_string(U.size()) + " elements, not 2");
  current_ = set_->command(Eigen::Vector2d(U[0], U[1]));
  begin();
}

}  // namespace skygraph
