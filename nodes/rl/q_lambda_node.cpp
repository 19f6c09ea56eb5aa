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
  current_ = previous_ = Taken{};
  td_error_ = 0;
}

fa::ActionRef QLambdaNode::ref(const Taken& a) const {
  return {a.choice, q_->actionDimension() > 0 ? &a.u : nullptr};
}

void QLambdaNode::onEpisodeStart(const EpisodeInfo&) {
  alpha_ = rl::stepSize(alpha0(), alpha_decay(), episodes_, alpha_min());
  tau_ = rl::temperature(tau0(), tau_decay(), episodes_, tau_min());
  learner_->startEpisode();
  current_.active = previous_.active = false;
  choose();
}

void QLambdaNode::choose() {
  const Eigen::VectorXd& phi = features.get();
  if (phi.size() != q_->featureSize())
    fail("features has " + std::to_string(phi.size()) + " elements; the approximator expects " +
         std::to_string(q_->featureSize()));
  q_->choiceValues(phi, values_);
  auto uniform = [this] { return rng().uniform(); };
  int i = 0;
  try {
    i = fa::boltzmannSelect(values_, tau_, uniform);
  } catch (const std::invalid_argument& e) {
    fail(std::string("Q is not a number at the current state (") + e.what() + ")");
  }
  current_.phi = phi;
  current_.choice = i;
  if (q_->actionDimension() > 0) q_->choiceAction(i, current_.u);
  current_.reward = 0;
  current_.active = true;
  learner_->chose(current_.phi, ref(current_));
  action.emit({i});
  if (q_->actionDimension() > 0) continuous_action.emit(current_.u);
}

void QLambdaNode::learn(Taken& a, const Eigen::VectorXd& phi_next, bool terminal) {
  if (!a.active) return;
  learner_->update(a.phi, ref(a), a.reward, terminal ? nullptr : &phi_next, alpha_);
  td_error_ = learner_->tdError();
  // A NaN anywhere in theta shows in the next TD error; stop before it reaches the logs.
  if (!std::isfinite(td_error_))
    fail("Q diverged: the TD error is " + formatNumber(td_error_) + " in episode " +
         std::to_string(episodes_));
  a.active = false;
  transition.emit({nullptr, &a.phi, a.choice, a.reward, nullptr, &phi_next, terminal, td_error_,
                   q_->actionDimension() > 0 ? &a.u : nullptr});
}

void QLambdaNode::onActionEnd() {
  if (value_timing() == "now") {
    learn(current_, features.get(), false);
    choose();
    return;
  }
  // SkyAI's order: u_{n+1} is chosen before u_n is learned from, so the values cached at each
  // choice are one update old when the update uses them.
  std::swap(previous_, current_);
  choose();
  learn(previous_, features.get(), false);
}

void QLambdaNode::onEpisodeEnd(const EpisodeResult& result) {
  const bool terminal = !isTruncation(result.end_reason) && terminal_value() == "zero";
  learn(current_, features.get(), terminal);
  ++episodes_;
}

void QLambdaNode::saveState(Json& s) const { s["episodes"] = episodes_; }

void QLambdaNode::loadState(const Json& s) { episodes_ = s.at("episodes").get<long>(); }

}  // namespace skygraph
