#include "nodes/fa/fa_nodes.h"

#include <stdexcept>

namespace skygraph {

void ApproximatorNode::loadState(const Json& s) {
  Eigen::VectorXd p;
  if (auto err = fromJson(s.at("parameters"), p)) fail("checkpoint: " + *err);
  if (p.size() != avf_->parameterSize())
    fail("checkpoint holds " + std::to_string(p.size()) + " parameters, the approximator " +
         std::to_string(avf_->parameterSize()));
  avf_->parameters() = p;
}

void LinearQNode::reset() {
  try {
    q_ = std::make_unique<fa::LinearQ>(feature_count.get(), action_count.get());
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  avf_ = q_.get();
}

void WireFittingNode::reset() {
  const fa::WireSet& w = wires.get();
  if (w.count < 1 || w.dimension < 1 || !w.initialize) fail("the action node offers no wires");
  std::vector<Eigen::VectorXd> initial(static_cast<size_t>(w.count), Eigen::VectorXd(w.dimension));
  for (int i = 0; i < w.count; ++i) w.initialize(i, initial[static_cast<size_t>(i)]);
  try {
    wf_ = std::make_unique<fa::WireFitting>(feature_count.get(), initial, smoothing());
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  if (w.constrain) wf_->setConstraint(w.constrain);
  wf_->setGradientClip(gradient_clip());
  avf_ = wf_.get();
}

}  // namespace skygraph
