#include "nodes/model/model_nodes.h"

#include <stdexcept>

#include "engine/core/graph.h"

namespace skygraph {

// --- dynamics ----------------------------------------------------------------------------

void DynamicsModelNode::learn(const model::Transition& t) {
  const bf::NGnet* net = network();
  auto features = [&](const Eigen::VectorXd* given, const Eigen::VectorXd* x, Eigen::VectorXd& out,
                      const char* what) -> const Eigen::VectorXd& {
    if (given) return *given;
    if (!net || !x)
      fail(std::string("a transition without ") + what + " needs `bfs` and the state to compute it");
    net->features(*x, out);
    return out;
  };
  if (model_->usesState() && (!t.x || !t.x_next))
    fail("a transition without its states: MixFS learns from x and x' (link the planner's "
         "`state` or send them)");
  static const Eigen::VectorXd none;
  try {
    const Eigen::VectorXd& phi = features(t.phi, t.x, phi_, "phi");
    const Eigen::VectorXd& phi_next = features(t.phi_next, t.x_next, phi_next_, "phi'");
    model_->update(t.x ? *t.x : none, phi, t.action, t.x_next ? *t.x_next : none, phi_next,
                   alpha());
    if (!model_->lastUpdateFinite() || !phi.allFinite())
      fail("the model of action " + std::to_string(t.action) +
           " is no longer finite: F_a would be NaN (a non-finite state or feature came in)");
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
}

const int& DynamicsModelNode::countExtractions() {
  extractions_ = model_ptr_ ? static_cast<int>(model_ptr_->extractions()) : 0;
  return extractions_;
}

void DynamicsModelNode::loadState(const Json& s) {
  try {
    model_->load(s.at("model"));
    episodes_ = s.at("episodes").get<long>();
  } catch (const std::exception& e) {
    fail(std::string("checkpoint: ") + e.what());
  }
}

void DynamicsModelNode::onEpisodeEnd(const EpisodeResult&) {
  ++episodes_;
  if (!save_model().empty() && episodes_ % save_every() == 0) writeModel();
}

void DynamicsModelNode::writeModel() {
  std::string why;
  if (graph() && !graph()->writeOutput(save_model(), fileText(), why))
    warn("parameter 'save_model': the model is not saved: " + why);
}

void SimpleDynamicsNode::reset() {
  try {
    model_ = std::make_unique<model::SimpleDynamics>(feature_count.get(), action_count.get(),
                                                     constrain());
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  model_ptr_ = model_.get();
  episodes_ = 0;
}

std::vector<ConfigProblem> MixFSDynamicsNode::configure() {
  reusing_ = false;
  if (reuse_file().empty()) return {};
  std::string error;
  if (!model::readReusedDynamics(inputPath(reuse_file()), reused_, error))
    return {{"reuse_file", error}};
  reusing_ = true;
  return {};
}

void MixFSDynamicsNode::reset() {
  auto m = std::unique_ptr<model::MixFSDynamics>();
  try {
    m = std::make_unique<model::MixFSDynamics>(bfs.get(), action_count.get(), constrain());
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  if (reusing_) {
    if (reused_.state_dimension != m->stateSize() || reused_.actions != m->actionCount())
      fail("parameter 'reuse_file': the model in '" + reuse_file() + "' has a " +
           std::to_string(reused_.state_dimension) + "-dimensional state and " +
           std::to_string(reused_.actions) + " actions; this one has " +
           std::to_string(m->stateSize()) + " and " + std::to_string(m->actionCount()));
    const std::string here = bfs.sourceMeaning();
    if (!reused_.state.empty() && !here.empty() && reused_.state != here)
      fail("parameter 'reuse_file': the model in '" + reuse_file() + "' was learned over \"" +
           reused_.state + "\", but the BFs here are over \"" + here + "\"");
    m->reuse(reused_.A, reused_.d);
  }
  model_ = std::move(m);
  model_ptr_ = model_.get();
  episodes_ = 0;
}

std::string MixFSDynamicsNode::fileText() const {
  return model::mixfsFileText(static_cast<const model::MixFSDynamics&>(*model_),
                              bfs.sourceMeaning());
}

// --- reward ------------------------------------------------------------------------------

std::vector<ConfigProblem> RewardModelNode::configure() {
  sources_.clear();
  if (state_max().size() != state_min().size())
    return {{"state_max", "has " + std::to_string(state_max().size()) + " values, state_min has " +
                              std::to_string(state_min().size())}};
  for (Eigen::Index d = 0; d < state_min().size(); ++d)
    if (!(state_min()[d] <= state_max()[d]))
      return {{"state_max", "is below state_min in dimension " + std::to_string(d)}};
  if (reward_sources().empty()) return {};
  std::string error;
  if (!model::readRewardSources(inputPath(reward_sources()), state_min(), state_max(), sources_,
                                error))
    return {{"reward_sources", error}};
  return {};
}

void RewardModelNode::reset() {
  const bf::NGnet& net = bfs.get();
  try {
    model_ = std::make_unique<model::RewardModel>(net.size(), action_count.get());
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  model_ptr_ = model_.get();
  if (sources_.empty()) return;
  if (state_min().size() != net.dimension())
    fail("parameter 'reward_sources': the sources are " + std::to_string(state_min().size()) +
         "-dimensional (state_min), the BFs " + std::to_string(net.dimension()) + "-dimensional");
  Eigen::MatrixXd phi(static_cast<Eigen::Index>(sources_.size()), net.size());
  Eigen::VectorXd r(phi.rows());
  for (size_t i = 0; i < sources_.size(); ++i) {
    net.features(sources_[i].x, phi_);
    phi.row(static_cast<Eigen::Index>(i)) = phi_.transpose();
    r[static_cast<Eigen::Index>(i)] = sources_[i].reward;
  }
  model_->embedSources(phi, r);
}

void RewardModelNode::learn(const model::Transition& t) {
  try {
    if (t.phi) {
      model_->update(*t.phi, t.action, t.reward, alpha());
    } else if (t.x) {
      bfs.get().features(*t.x, phi_);
      model_->update(phi_, t.action, t.reward, alpha());
    } else {
      fail("a transition without phi or x");
    }
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
}

void RewardModelNode::loadState(const Json& s) {
  try {
    model_->load(s.at("model"));
  } catch (const std::exception& e) {
    fail(std::string("checkpoint: ") + e.what());
  }
}

}  // namespace skygraph
