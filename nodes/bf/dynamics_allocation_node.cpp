#include "nodes/bf/dynamics_allocation_node.h"

#include <stdexcept>

#include "engine/core/graph.h"
#include "nodes/bf/bf_file.h"
#include "nodes/bf/em_ngnet.h"

namespace skygraph {

void DynamicsAllocationNode::reset() {
  xs_.clear();
  us_.clear();
  ys_.clear();
  have_last_ = false;
  step_ = 0;
  episodes_done_ = 0;
  samples_ = 0;
}

void DynamicsAllocationNode::onEpisodeStart(const EpisodeInfo&) {
  have_last_ = false;
  step_ = 0;
}

void DynamicsAllocationNode::onControlStep(const StepInfo& s) {
  if (episodes_done_ >= episodes()) return;
  const Eigen::VectorXd& x = state.get();
  // The command that moved the robot during this step is the one read before it.
  if (have_last_ && step_ % every() == 0 && x.allFinite() && last_u_.size() > 0) {
    xs_.push_back(last_x_);
    us_.push_back(last_u_);
    ys_.push_back((x - last_x_) / s.dt);
    samples_ = static_cast<int>(xs_.size());
  }
  ++step_;
  last_x_ = x;
  last_u_ = command.get();
  have_last_ = true;
}

void DynamicsAllocationNode::onEpisodeEnd() {
  if (++episodes_done_ == episodes()) fit();
}

void DynamicsAllocationNode::fit() {
  if (xs_.empty()) fail("no samples were recorded: is `control_step` linked after the sim's?");
  const auto n = static_cast<Eigen::Index>(xs_.size());
  bf::EmNGnetData data;
  data.x.resize(n, xs_.front().size());
  data.u.resize(n, us_.front().size());
  data.y.resize(n, ys_.front().size());
  for (Eigen::Index i = 0; i < n; ++i) {
    if (xs_[i].size() != data.x.cols() || us_[i].size() != data.u.cols())
      fail("the state or command changed size during the run");
    data.x.row(i) = xs_[i].transpose();
    data.u.row(i) = us_[i].transpose();
    data.y.row(i) = ys_[i].transpose();
  }
  bf::EmNGnetSpec spec;
  spec.units = units();
  spec.max_iterations = max_iterations();
  bf::EmNGnetResult model;
  try {
    model = bf::trainEmNGnet(data, spec, [this] { return rng().uniform(); });
  } catch (const std::invalid_argument& e) {
    fail(std::string("EM: ") + e.what());
  }
  std::string why = "no run directory";
  const auto path =
      graph() ? graph()->writeOutput(save_bfs(), bf::bfFileText(model.bfs, "dynamics", state.sourceMeaning()), why)
              : std::nullopt;
  if (!path) fail("parameter 'save_bfs': " + why);
  const double ll = model.log_likelihood.empty() ? 0.0 : model.log_likelihood.back();
  note("fitted " + std::to_string(model.bfs.size()) + " BFs to " + std::to_string(n) +
       " samples (" + std::to_string(model.iterations) + " EM iterations, " +
       std::to_string(model.divisions) + " divisions, " + std::to_string(model.deletions) +
       " deletions, log-likelihood " + formatNumber(ll) + "); saved to " + path->string());
}

}  // namespace skygraph
