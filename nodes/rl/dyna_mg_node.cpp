#include "nodes/rl/dyna_mg_node.h"

#include <cmath>
#include <stdexcept>

namespace skygraph {

void DynaMGNode::reset() {
  auto* q = dynamic_cast<fa::LinearQ*>(avf.get());
  if (!q) fail("Dyna-MG plans over a linear Q: link a LinearQ's avf");
  rl::MGConfig c;
  c.gamma = gamma();
  c.alpha = alpha();
  c.n_pln = n_pln();
  c.th1 = th1();
  c.th2 = th2();
  try {
    planner_ = std::make_unique<rl::MGPlanner>(*q, *dynamics.get(), *reward_model.get(), c);
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  if (dynamics.get()->usesState() && !state.linked())
    fail("the dynamics model learns over the state: link `state`");
  queue_size_ = pops_ = 0;
  zero_features_ = Eigen::VectorXd::Zero(q->featureSize());
}

void DynaMGNode::onEpisodeStart(const EpisodeInfo&) {
  if (state.linked()) x_ = state.get();
}

void DynaMGNode::onTransition(const model::Transition& t) {
  model::Transition full = t;
  if (state.linked()) {
    x_next_ = state.get();
    if (!full.x) full.x = &x_;
    if (!full.x_next) full.x_next = &x_next_;
  }
  if (t.terminal && terminal_model() == "zero") full.phi_next = &zero_features_;
  model_update.emit(full);  // lines 13-14, before planning reads the models
  if (t.phi) planner_->enqueue(*t.phi, t.td_error);
  queue_size_ = static_cast<int>(planner_->queue().size());
  pops_ = planner_->plan();
  if (state.linked()) std::swap(x_, x_next_);
}

void DynaMGNode::saveState(Json& s) const {
  s["queue"] = toJson(planner_->queue().priorities());
  if (state.linked()) s["x"] = toJson(x_);
}

void DynaMGNode::loadState(const Json& s) {
  Eigen::VectorXd p;
  if (auto e = fromJson(s.at("queue"), p)) fail("checkpoint: queue: " + *e);
  try {
    planner_->queue().setPriorities(p);
  } catch (const std::invalid_argument& e) {
    fail(std::string("checkpoint: ") + e.what());
  }
  if (s.contains("x"))
    if (auto e = fromJson(s.at("x"), x_)) fail("checkpoint: x: " + *e);
}

}  // namespace skygraph
