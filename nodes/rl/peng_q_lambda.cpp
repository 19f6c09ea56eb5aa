#include "nodes/rl/peng_q_lambda.h"

#include <stdexcept>
#include <string>

namespace skygraph::rl {

PengQLambda::PengQLambda(fa::ActionValueFunction& afv, PengQLambdaConfig config)
    : afv_(afv), config_(config) {
  auto unit = [](double x) { return x >= 0 && x <= 1; };
  if (!unit(config.gamma))
    throw std::invalid_argument("PengQLambda: gamma must be in [0, 1], got " +
                                std::to_string(config.gamma));
  if (!unit(config.lambda))
    throw std::invalid_argument("PengQLambda: lambda must be in [0, 1], got " +
                                std::to_string(config.lambda));
  if (!(config.trace_max > 0))
    throw std::invalid_argument("PengQLambda: trace_max must be > 0, got " +
                                std::to_string(config.trace_max));
  const Eigen::Index n = afv.parameterSize();
  trace_ = Eigen::VectorXd::Zero(n);
  gradient_ = Eigen::VectorXd::Zero(n);
  for (Choice& c : waiting_) c.gradient = Eigen::VectorXd::Zero(n);
}

void PengQLambda::startEpisode() {
  trace_.setZero();
  waiting_count_ = 0;
}

void PengQLambda::chose(const Eigen::VectorXd& phi_n, const fa::ActionRef& a_n) {
  if (config_.timing != ValueTiming::AtSelection) return;
  if (waiting_count_ == 2)
    throw std::logic_error("PengQLambda: a third choice before the update of the first");
  Choice& c = waiting_[(oldest_ + waiting_count_) % 2];
  c.index = a_n.index;
  c.q = afv_.value(phi_n, a_n);
  c.v = afv_.maxValue(phi_n);
  c.gradient.setZero();
  afv_.addGradient(phi_n, a_n, 1.0, c.gradient);
  ++waiting_count_;
}

void PengQLambda::update(const Eigen::VectorXd& phi_n, const fa::ActionRef& a_n, double reward,
                         const Eigen::VectorXd* phi_next, double alpha) {
  Eigen::VectorXd& theta = afv_.parameters();
  if (theta.size() != trace_.size())
    throw std::logic_error("PengQLambda: the action value function has " +
                           std::to_string(theta.size()) + " parameters, the trace " +
                           std::to_string(trace_.size()));
  double q = 0, v = 0;
  const Eigen::VectorXd* gradient = &gradient_;
  if (config_.timing == ValueTiming::Now) {
    q = afv_.value(phi_n, a_n);
    v = afv_.maxValue(phi_n);
    if (afv_.isLinear()) {
      // A linear Q's gradient is phi in one block and does not depend on theta, so eqs. 2.1c-d
      // go through addGradient without a dense gradient vector: the same numbers, fewer passes.
      const double target = reward + (phi_next ? config_.gamma * afv_.maxValue(*phi_next) : 0.0);
      const double e = target - v;  // eq. 2.1a
      td_error_ = target - q;       // eq. 2.1b
      theta.noalias() += (alpha * e) * trace_;
      afv_.addGradient(phi_n, a_n, alpha * td_error_, theta);  // eq. 2.1c
      updateLinearTrace(phi_n, a_n);                          // eq. 2.1d
      afv_.afterUpdate();
      return;
    }
    gradient_.setZero();
    afv_.addGradient(phi_n, a_n, 1.0, gradient_);
  } else {
    if (waiting_count_ == 0) throw std::logic_error("PengQLambda: update without a chose()");
    const Choice& c = waiting_[oldest_];
    if (c.index != a_n.index)
      throw std::logic_error("PengQLambda: update for action " + std::to_string(a_n.index) +
                             ", but the oldest choice was " + std::to_string(c.index));
    q = c.q;
    v = c.v;
    gradient = &c.gradient;
    oldest_ = (oldest_ + 1) % 2;
    --waiting_count_;
  }
  const double target = reward + (phi_next ? config_.gamma * afv_.maxValue(*phi_next) : 0.0);
  const double e = target - v;  // eq. 2.1a
  td_error_ = target - q;       // eq. 2.1b
  // eq. 2.1c
  theta.noalias() += (alpha * e) * trace_ + (alpha * td_error_) * *gradient;
  updateTrace(*gradient);
  afv_.afterUpdate();
}

void PengQLambda::updateLinearTrace(const Eigen::VectorXd& phi_n, const fa::ActionRef& a_n) {
  const double decay = config_.gamma * config_.lambda;
  switch (config_.trace) {
    case TraceKind::Replacing:
      afv_.addGradient(phi_n, a_n, 1.0, trace_);
      trace_ = (decay * trace_).cwiseMin(config_.trace_max);
      break;
    case TraceKind::ReplacingMax:
      // max(Tr, grad Q) differs from Tr only where grad Q is non-zero, in a's block.
      gradient_.setZero();
      afv_.addGradient(phi_n, a_n, 1.0, gradient_);
      trace_ = decay * trace_.cwiseMax(gradient_);
      break;
    case TraceKind::Accumulating:
      afv_.addGradient(phi_n, a_n, 1.0, trace_);
      trace_ *= decay;  // eq. 2.1d
      break;
  }
}

void PengQLambda::updateTrace(const Eigen::VectorXd& gradient) {
  const double decay = config_.gamma * config_.lambda;
  const TraceKind kind = afv_.isLinear() ? config_.trace : TraceKind::Accumulating;
  switch (kind) {
    case TraceKind::Replacing:
      trace_ = (decay * (trace_ + gradient)).cwiseMin(config_.trace_max);
      break;
    case TraceKind::ReplacingMax:
      trace_ = decay * trace_.cwiseMax(gradient);
      break;
    case TraceKind::Accumulating:
      trace_ = decay * (trace_ + gradient);  // eq. 2.1d
      break;
  }
}

}  // namespace skygraph::rl
