#include "nodes/fa/wire_fitting.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace skygraph::fa {

WireFitting::WireFitting(Eigen::Index feature_size, const std::vector<Eigen::VectorXd>& initial_u,
                         double smoothing)
    : feature_size_(feature_size),
      action_dim_(initial_u.empty() ? 0 : initial_u.front().size()),
      wires_(static_cast<int>(initial_u.size())),
      stride_(feature_size + action_dim_),
      smoothing_(smoothing) {
  if (feature_size < 1)
    throw std::invalid_argument("WireFitting: feature size must be >= 1, got " +
                                std::to_string(feature_size));
  if (initial_u.empty()) throw std::invalid_argument("WireFitting: no control wires");
  if (action_dim_ < 1) throw std::invalid_argument("WireFitting: U_0 is empty");
  if (!std::isfinite(smoothing) || smoothing < 0)
    throw std::invalid_argument("WireFitting: smoothing factor C must be finite and >= 0, got " +
                                std::to_string(smoothing));
  params_ = Eigen::VectorXd::Zero(stride_ * wires_);
  for (int i = 0; i < wires_; ++i) {
    if (initial_u[i].size() != action_dim_)
      throw std::invalid_argument("WireFitting: U_" + std::to_string(i) + " has " +
                                  std::to_string(initial_u[i].size()) + " elements, U_0 has " +
                                  std::to_string(action_dim_));
    params_.segment(controlOffset(i), action_dim_) = initial_u[i];
  }
  q_.resize(wires_);
  d_.resize(wires_);
}

int WireFitting::checkedWire(int wire) const {
  if (wire < 0 || wire >= wires_)
    throw std::out_of_range("WireFitting: wire " + std::to_string(wire) + " is outside 0.." +
                            std::to_string(wires_ - 1));
  return wire;
}

Eigen::Ref<Eigen::VectorXd> WireFitting::theta(int wire) {
  return params_.segment(thetaOffset(checkedWire(wire)), feature_size_);
}
Eigen::Ref<const Eigen::VectorXd> WireFitting::theta(int wire) const {
  return params_.segment(thetaOffset(checkedWire(wire)), feature_size_);
}
Eigen::Ref<Eigen::VectorXd> WireFitting::controlVector(int wire) {
  return params_.segment(controlOffset(checkedWire(wire)), action_dim_);
}
Eigen::Ref<const Eigen::VectorXd> WireFitting::controlVector(int wire) const {
  return params_.segment(controlOffset(checkedWire(wire)), action_dim_);
}

void WireFitting::choiceValues(const Eigen::VectorXd& phi, Eigen::VectorXd& values) const {
  if (phi.size() != feature_size_)
    throw std::invalid_argument("WireFitting: phi has " + std::to_string(phi.size()) +
                                " elements, expected " + std::to_string(feature_size_));
  values.resize(wires_);
  for (int i = 0; i < wires_; ++i)
    values(i) = params_.segment(thetaOffset(i), feature_size_).dot(phi);
}

double WireFitting::maxValue(const Eigen::VectorXd& phi) const {
  choiceValues(phi, q_);
  return q_.maxCoeff();
}

Eigen::Ref<const Eigen::VectorXd> WireFitting::actionOf(const ActionRef& a) const {
  if (a.value == nullptr) return controlVector(a.index);
  if (a.value->size() != action_dim_)
    throw std::invalid_argument("WireFitting: action has " + std::to_string(a.value->size()) +
                                " elements, expected " + std::to_string(action_dim_));
  return *a.value;
}

double WireFitting::interpolate(const Eigen::VectorXd& phi, const ActionRef& a) const {
  const Eigen::Ref<const Eigen::VectorXd> u = actionOf(a);
  choiceValues(phi, q_);
  const double q_max = q_.maxCoeff(&argmax_q_);
  zero_count_ = 0;
  double zero_sum = 0;
  for (int i = 0; i < wires_; ++i) {
    // eq. 2.7
    d_(i) = (u - params_.segment(controlOffset(i), action_dim_)).squaredNorm() +
            smoothing_ * (q_max - q_(i));
    if (d_(i) == 0) {
      ++zero_count_;
      zero_sum += q_(i);
    }
  }
  // eq. 2.6 as epsilon -> 0+: multiplying through by epsilon, the wires with d_i = 0 keep weight
  // 1 and all others vanish, so Q is the mean q_i over that set (with C > 0 every member has
  // q_i = max q, so Q = max q).
  if (zero_count_ > 0) return zero_sum / zero_count_;
  // All d_i > 0: weights 1/d_i rescaled by d_min to r_i = d_min/d_i in (0, 1], which cannot
  // overflow; Q is written as q_k plus a correction so that it does not cancel near a wire.
  const double d_min = d_.minCoeff(&argmin_d_);
  const double q_k = q_(argmin_d_);
  sum_ratio_ = 0;
  spread_ = 0;
  for (int i = 0; i < wires_; ++i) {
    sum_ratio_ += d_min / d_(i);
    if (i != argmin_d_) spread_ += (q_(i) - q_k) / d_(i);
  }
  return q_k + d_min * spread_ / sum_ratio_;
}

double WireFitting::value(const Eigen::VectorXd& phi, const ActionRef& a) const {
  return interpolate(phi, a);
}

void WireFitting::addGradient(const Eigen::VectorXd& phi, const ActionRef& a, double scale,
                              Eigen::VectorXd& target) const {
  if (target.size() != params_.size())
    throw std::invalid_argument("WireFitting: gradient target has " +
                                std::to_string(target.size()) + " elements, expected " +
                                std::to_string(params_.size()));
  interpolate(phi, a);  // fills the scratch the gradient is made of
  if (zero_count_ > 0) {
    // Near a wire with d_k = 0, Q = q_k + d_k sum_{i!=k} (q_i - q_k)/d_i + O(d_k^2), and d_k has
    // zero gradient there (u = U_k, and q_k is the max). So only theta of the zero set moves;
    // among tied wires the mean is the symmetric subgradient.
    const double share = 1.0 / zero_count_;
    for (int i = 0; i < wires_; ++i)
      if (d_(i) == 0) addClipped(share, phi, scale, target.segment(thetaOffset(i), feature_size_));
    return;
  }
  const Eigen::Ref<const Eigen::VectorXd> u = actionOf(a);
  const double d_min = d_(argmin_d_);
  const double q_k = q_(argmin_d_);
  const double correction = d_min * spread_ / sum_ratio_;
  // b_j = dQ/dd_j = w_j^2 (Q - q_j) / sum_i w_i, with w = 1/d, in the rescaled form.
  auto b = [&](int j) {
    if (j == argmin_d_) return spread_ / (sum_ratio_ * sum_ratio_);
    return (d_min / d_(j)) / sum_ratio_ * ((q_k - q_(j)) + correction) / d_(j);
  };
  double sum_b = 0;
  for (int j = 0; j < wires_; ++j) sum_b += b(j);
  for (int j = 0; j < wires_; ++j) {
    const double b_j = b(j);
    // dQ/dq_j = w_j/sum w - C b_j + [j = argmax q] C sum_i b_i: d_i holds C (max q - q_i).
    double dq = (d_min / d_(j)) / sum_ratio_ - smoothing_ * b_j;
    if (j == argmax_q_) dq += smoothing_ * sum_b;
    if (clip_ <= 0) {
      target.segment(thetaOffset(j), feature_size_) += (scale * dq) * phi;
      // dd_j/dU_j = 2 (U_j - u)
      target.segment(controlOffset(j), action_dim_) +=
          (2 * scale * b_j) * (params_.segment(controlOffset(j), action_dim_) - u);
      continue;
    }
    addClipped(dq, phi, scale, target.segment(thetaOffset(j), feature_size_));
    auto U = target.segment(controlOffset(j), action_dim_);
    for (Eigen::Index k = 0; k < action_dim_; ++k)
      U(k) += scale * std::clamp(2 * b_j * (params_(controlOffset(j) + k) - u(k)), -clip_, clip_);
  }
}

void WireFitting::addClipped(double factor, const Eigen::VectorXd& v, double scale,
                             Eigen::Ref<Eigen::VectorXd> target) const {
  if (clip_ <= 0) {
    target += (scale * factor) * v;
    return;
  }
  for (Eigen::Index k = 0; k < v.size(); ++k)
    target(k) += scale * std::clamp(factor * v(k), -clip_, clip_);
}

void WireFitting::afterUpdate() {
  if (!constraint_) return;
  for (int i = 0; i < wires_; ++i) constraint_(i, params_.segment(controlOffset(i), action_dim_));
}

}  // namespace skygraph::fa
