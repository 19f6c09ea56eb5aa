#include "nodes/rl/q_lambda_node.h"

#include <cmath>
#include <stdexcept>

#include "nodes/fa/selection.h"
#include "nodes/rl/schedules.h"

namespace skygraph {

void QLambdaNode::reset() {
  q_ = avf.get();
  if (!q_) fail("the approximator is not ready");
  rl::PengQLambdaConfig c;
  c.gamma = gamma();
  c.lambda = lambda();
  c.trace = trace() == "replacing"       ? rl::TraceKind::Replacing
            : trace() == "replacing_max" ? rl::TraceKind::ReplacingMax
                                         : rl::TraceKind::Accumulating;
  c.timing = value_timing() == "now" ? rl::ValueTiming::Now : rl::ValueTiming::AtSelection;
  learner_ = std::make_unique<rl::PengQLambda>(*q_, c);
  episodes_ = 0;
  acting_ = false;
  reward_sum_ = 0;
  td_error_ = 0;
}

fa::ActionRef QLambdaNode::taken() const {
  return {choice_, q_->actionDimension() > 0 ? &u_n_ : nullptr};
}

void QLambdaNode::onEpisodeStart(const EpisodeInfo&) {
  alpha_ = rl::stepSize(alpha0(), alpha_decay(), episodes_, alpha_min());
  tau_ = rl::temperature(tau0(), tau_decay(), episodes_, tau_min());
  learner_->startEpisode();
  acting_ = false;
  choose();
}

void QLambdaNode::choose() {
  const Eigen::VectorXd& phi = features.get();
  if (phi.size() != q_->featureSize())
    fail("features has " + std::to_string(phi.size()) + " elements; the approximator expects " +
         std::to_string(q_->featureSize()));
  q_->choiceValues(phi, values_);
  auto uniform = [this] { return rng().uniform(); };
  try {
    choice_ = fa::boltzmannSelect(values_, tau_, uniform);
  } catch (const std::invalid_argument& e) {
    fail(std::string("Q is not a number at the current state (") + e.what() + ")");
  }
  phi_n_ = phi;
  if (q_->actionDimension() > 0) q_->choiceAction(choice_, u_n_);
  learner_->chose(phi_n_, taken());
  acting_ = true;
  reward_sum_ = 0;
  action.emit({choice_});
  if (q_->actionDimension() > 0) continuous_action.emit(u_n_);
}

void QLambdaNode::learn(const Eigen::VectorXd* phi_next) {
  if (!acting_) return;
  learner_->update(phi_n_, taken(), reward_sum_, phi_next, alpha_);
  td_error_ = learner_->tdError();
  // A NaN anywhere in theta shows in the next TD error; stop before it reaches the logs.
  if (!std::isfinite(td_error_))
    fail("Q diverged: the TD error is " + formatNumber(td_error_) + " in episode " +
         std::to_string(episodes_));
  acting_ = false;
}

void QLambdaNode::onActionEnd() {
  learn(&features.get());
  choose();
}

void QLambdaNode::onEpisodeEnd(const EpisodeResult& result) {
  const bool terminal = !isTruncation(result.end_reason) && terminal_value() == "zero";
  learn(terminal ? nullptr : &features.get());
  ++episodes_;
}

void QLambdaNode::saveState(Json& s) const { s["episodes"] = episodes_; }

void QLambdaNode::loadState(const Json& s) { episodes_ = s.at("episodes").get<long>(); }

}  // namespace skygraph
