#include "nodes/action/dcob.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace skygraph::action {
namespace {

std::vector<Eigen::VectorXd> centersOf(const BFTrans& bftrans) {
  std::vector<Eigen::VectorXd> centers;
  centers.reserve(static_cast<std::size_t>(bftrans.size()));
  for (Eigen::Index k = 0; k < bftrans.size(); ++k) centers.push_back(bftrans.q_center(k));
  return centers;
}

void requireIndex(Eigen::Index a, Eigen::Index size, const char* what) {
  if (a < 0 || a >= size) {
    throw std::out_of_range(std::string(what) + " " + std::to_string(a) + " outside [0, " +
                            std::to_string(size) + ")");
  }
}

}  // namespace

DCOB::DCOB(std::vector<double> I, const BFTrans& bftrans)
    : I_(std::move(I)), K_(bftrans.size()), targets_(centersOf(bftrans)) {
  if (I_.empty()) throw std::invalid_argument("DCOB needs at least one interval factor");
  for (double g : I_) {
    if (!(g > 0.0) || !std::isfinite(g)) {
      throw std::invalid_argument("DCOB: interval factor " + std::to_string(g) +
                                  " is not positive and finite");
    }
  }
}

Eigen::Index DCOB::index(DcobAction action) const {
  requireIndex(action.m, static_cast<Eigen::Index>(I_.size()), "interval index");
  requireIndex(action.k, K_, "BF index");
  return action.k * static_cast<Eigen::Index>(I_.size()) + action.m;
}

DcobAction DCOB::action(Eigen::Index a) const {
  requireIndex(a, size(), "DCOB action");
  const auto n_I = static_cast<Eigen::Index>(I_.size());
  return {a % n_I, a / n_I};
}

double DCOB::interval_factor(Eigen::Index a) const {
  return I_[static_cast<std::size_t>(action(a).m)];
}

const Eigen::VectorXd& DCOB::target(Eigen::Index a) const {
  return targets_[static_cast<std::size_t>(action(a).k)];
}

void DCOB::start(Eigen::Index a, const Eigen::Ref<const Eigen::VectorXd>& x_n,
                 const Eigen::Ref<const Eigen::VectorXd>& phi, BFTrans& bftrans) const {
  const DcobAction ak = action(a);
  if (bftrans.size() != K_) throw std::invalid_argument("DCOB::start: BFTrans of another BF set");
  bftrans.start(x_n, phi, I_[static_cast<std::size_t>(ak.m)],
                targets_[static_cast<std::size_t>(ak.k)]);
}

WFDCOB::WFDCOB(std::vector<IntervalRange> I_R, const BFTrans& bftrans)
    : I_R_(std::move(I_R)),
      K_(bftrans.size()),
      dim_q_(bftrans.qDimension()),
      centers_(centersOf(bftrans)),
      d_n_(bftrans.d_n()) {
  if (I_R_.empty()) throw std::invalid_argument("WF-DCOB needs at least one interval range");
  for (const auto& r : I_R_) {
    if (!(r.g_s > 0.0 && r.g_s <= r.g_e && std::isfinite(r.g_e))) {
      throw std::invalid_argument("WF-DCOB: interval range (" + std::to_string(r.g_s) + ", " +
                                  std::to_string(r.g_e) + ") breaks 0 < g_s <= g_e (eq. 4.9)");
    }
  }
}

DcobAction WFDCOB::wire(Eigen::Index i) const {
  requireIndex(i, size(), "control wire");
  const auto n_I = static_cast<Eigen::Index>(I_R_.size());
  return {i % n_I, i / n_I};
}

void WFDCOB::checkWire(Eigen::Index i, Eigen::Index U_size) const {
  requireIndex(i, size(), "control wire");
  if (U_size != dimension()) {
    throw std::invalid_argument("WF-DCOB: U_i has size " + std::to_string(U_size) +
                                ", expected 1 + dim(Q) = " + std::to_string(dimension()));
  }
}

void WFDCOB::initialize(Eigen::Index i, Eigen::Ref<Eigen::VectorXd> U_i) const {
  checkWire(i, U_i.size());
  const DcobAction w = wire(i);
  const IntervalRange& r = I_R_[static_cast<std::size_t>(w.m)];
  U_i(0) = 0.5 * (r.g_s + r.g_e);                              // eq. 4.10a
  U_i.tail(dim_q_) = centers_[static_cast<std::size_t>(w.k)];  // eq. 4.10b
}

void WFDCOB::constrain(Eigen::Index i, Eigen::Ref<Eigen::VectorXd> U_i) const {
  checkWire(i, U_i.size());
  const DcobAction w = wire(i);
  const IntervalRange& r = I_R_[static_cast<std::size_t>(w.m)];
  U_i(0) = std::clamp(U_i(0), r.g_s, r.g_e);

  // Eq. 4.11: the offset keeps its direction and is shrunk to max norm d_n(k).
  const Eigen::VectorXd& center = centers_[static_cast<std::size_t>(w.k)];
  auto q_trg = U_i.tail(dim_q_);
  const double distance = (q_trg - center).lpNorm<Eigen::Infinity>();
  const double radius = d_n_(w.k);
  if (distance > radius) {
    const double scale = radius / distance;
    q_trg = center + scale * (q_trg - center);
  }
}

void WFDCOB::start(const Eigen::Ref<const Eigen::VectorXd>& U_i,
                   const Eigen::Ref<const Eigen::VectorXd>& x_n,
                   const Eigen::Ref<const Eigen::VectorXd>& phi, BFTrans& bftrans) {
  if (U_i.size() != 1 + bftrans.qDimension()) {
    throw std::invalid_argument("WF-DCOB::start: U_i has size " + std::to_string(U_i.size()) +
                                ", expected " + std::to_string(1 + bftrans.qDimension()));
  }
  bftrans.start(x_n, phi, U_i(0), U_i.tail(bftrans.qDimension()));
}

}  // namespace skygraph::action
