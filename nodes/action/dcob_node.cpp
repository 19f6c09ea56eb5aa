#include "nodes/action/dcob_node.h"

#include <stdexcept>

namespace skygraph {

void BFTransExecutor::reset() {
  const bf::NGnet& net = bfs.get();
  const Eigen::Index dx = net.dimension();
  const Eigen::MatrixXd Cp = cp().size() ? cp() : Eigen::MatrixXd::Identity(dx, dx);
  const Eigen::MatrixXd Cd = cd().size() ? cd() : Eigen::MatrixXd::Zero(Cp.rows(), dx);
  try {
    bftrans_ = std::make_unique<action::BFTrans>(net.bfs(), Cp, Cd, f_abbrev());
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  q_d_ = Eigen::VectorXd::Zero(bftrans_->qDimension());
}

void BFTransExecutor::startAt(double g, const Eigen::VectorXd& q_trg) {
  try {
    bftrans_->start(state.get(), features.get(), g, q_trg);
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  begin();
}

void BFTransExecutor::commandAt(double t_a, double dt, Eigen::VectorXd& u) {
  // Ctrl(x(t), q^d(t + dt)) of section 4.2.5.
  bftrans_->reference(t_a + dt, q_d_);
  if (controller() == "target")
    u = q_d_;
  else
    u.noalias() = q_d_ - bftrans_->Cp_hat() * state.get();
}

std::vector<ConfigProblem> DCOBNode::configure() {
  if (interval_factors().empty())
    return {{"interval_factors", "the set I is empty: DCOB would have no actions"}};
  return {};
}

void DCOBNode::reset() {
  BFTransExecutor::reset();
  dcob_.emplace(interval_factors(), *bftrans_);
  size_ = static_cast<int>(dcob_->size());
}

void DCOBNode::onExecute(const ActionIndex& a) {
  if (a.value < 0 || a.value >= size_)
    fail("action " + std::to_string(a.value) + " is outside 0.." + std::to_string(size_ - 1));
  startAt(dcob_->interval_factor(a.value), dcob_->target(a.value));
}

std::vector<ConfigProblem> WFDCOBNode::configure() {
  const Eigen::MatrixXd& r = interval_ranges();
  if (r.rows() == 0) return {{"interval_ranges", "I_R is empty: WF-DCOB would have no wires"}};
  if (r.cols() != 2) return {{"interval_ranges", "each range is a row [g_s, g_e]"}};
  for (Eigen::Index i = 0; i < r.rows(); ++i)
    if (!(r(i, 0) > 0 && r(i, 0) <= r(i, 1)))
      return {{"interval_ranges", "range " + std::to_string(i) + " breaks 0 < g_s <= g_e"}};
  return {};
}

void WFDCOBNode::reset() {
  BFTransExecutor::reset();
  std::vector<action::IntervalRange> ranges;
  for (Eigen::Index i = 0; i < interval_ranges().rows(); ++i)
    ranges.push_back({interval_ranges()(i, 0), interval_ranges()(i, 1)});
  wfdcob_.emplace(ranges, *bftrans_);
  size_ = static_cast<int>(wfdcob_->size());
  wire_set_.count = size_;
  wire_set_.dimension = static_cast<int>(wfdcob_->dimension());
  wire_set_.initialize = [this](int i, Eigen::Ref<Eigen::VectorXd> U) { wfdcob_->initialize(i, U); };
  wire_set_.constrain = [this](int i, Eigen::Ref<Eigen::VectorXd> U) { wfdcob_->constrain(i, U); };
}

void WFDCOBNode::onExecute(const Eigen::VectorXd& U) {
  if (U.size() != wfdcob_->dimension())
    fail("U has " + std::to_string(U.size()) + " elements, not " +
         std::to_string(wfdcob_->dimension()));
  startAt(U[0], U.tail(U.size() - 1));
}

}  // namespace skygraph
