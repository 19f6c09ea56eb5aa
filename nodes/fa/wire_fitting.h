// Wire-fitting (Baird and Klopf 1993) as section 2.2.2 uses it: control wires
// q_i(x) = theta_i^T phi(x) over NGnet features and constant u_i(x) = U_i, interpolated by
// eqs. 2.6-2.7. WF-DCOB (section 4.4) is this plus a constraint on each U_i (eq. 4.11).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <utility>
#include <vector>

#include "nodes/fa/action_value_function.h"

namespace skygraph::fa {

class WireFitting final : public ActionValueFunction {
 public:
  // May move U_i back into its region (eq. 4.11, or a box around a grid point); afterUpdate()
  // calls it for every wire.
  using Constraint = std::function<void(int wire, Eigen::Ref<Eigen::VectorXd> u_i)>;

  // C of eq. 2.7 in the thesis's experiments.
  static constexpr double kDefaultSmoothing = 0.001;

  // theta_i = 0 and U_i = initial_u[i] (section 2.2.2, eq. 4.10); one wire per element.
  // Throws std::invalid_argument on no wires, unequal or empty U_i, feature_size < 1, or a
  // negative or non-finite smoothing.
  WireFitting(Eigen::Index feature_size, const std::vector<Eigen::VectorXd>& initial_u,
              double smoothing = kDefaultSmoothing);

  void setConstraint(Constraint constraint) { constraint_ = std::move(constraint); }
  // Each element of grad Q (before any scaling) is clipped to [-c, c]; 0: no clip. Near a wire
  // (d_j -> 0) the U_j part grows as 1 / d_j, which SkyAI clips at 1.
  void setGradientClip(double c) { clip_ = c; }
  double gradientClip() const { return clip_; }

  int wireCount() const { return wires_; }
  Eigen::Index actionDimension() const override { return action_dim_; }
  void choiceAction(int i, Eigen::VectorXd& u) const override { u = controlVector(i); }
  double smoothing() const { return smoothing_; }
  Eigen::Ref<Eigen::VectorXd> theta(int wire);
  Eigen::Ref<const Eigen::VectorXd> theta(int wire) const;
  Eigen::Ref<Eigen::VectorXd> controlVector(int wire);
  Eigen::Ref<const Eigen::VectorXd> controlVector(int wire) const;

  Eigen::Index featureSize() const override { return feature_size_; }
  Eigen::Index parameterSize() const override { return params_.size(); }
  int choiceCount() const override { return wires_; }
  // values(i) = q_i(x), what WF-Boltzmann (eq. 2.8) selects on.
  void choiceValues(const Eigen::VectorXd& phi, Eigen::VectorXd& values) const override;
  // max_i q_i(x): eq. 2.6 never exceeds it and reaches it at u = U_argmax.
  double maxValue(const Eigen::VectorXd& phi) const override;
  // Q(x, u) of eq. 2.6 with u = *a.value, or u = U_{a.index} when a.value is null. Either way
  // the gradient holds u fixed: it is the action taken, not a parameter.
  double value(const Eigen::VectorXd& phi, const ActionRef& a) const override;
  void addGradient(const Eigen::VectorXd& phi, const ActionRef& a, double scale,
                   Eigen::VectorXd& target) const override;
  Eigen::VectorXd& parameters() override { return params_; }
  const Eigen::VectorXd& parameters() const override { return params_; }
  void afterUpdate() override;
  bool isLinear() const override { return false; }

 private:
  // Fills q_, d_ and the indices below for (phi, u); returns Q(x, u).
  double interpolate(const Eigen::VectorXd& phi, const ActionRef& a) const;
  Eigen::Ref<const Eigen::VectorXd> actionOf(const ActionRef& a) const;
  Eigen::Index thetaOffset(int wire) const { return wire * stride_; }
  Eigen::Index controlOffset(int wire) const { return wire * stride_ + feature_size_; }
  int checkedWire(int wire) const;
  // target += scale * clip(factor * v), element by element, without allocating.
  void addClipped(double factor, const Eigen::VectorXd& v, double scale,
                  Eigen::Ref<Eigen::VectorXd> target) const;

  Eigen::Index feature_size_;
  Eigen::Index action_dim_;
  int wires_;
  Eigen::Index stride_;
  double smoothing_;
  double clip_ = 0;
  // (theta_1^T, U_1^T, theta_2^T, U_2^T, ...), the layout of section 2.2.2.
  Eigen::VectorXd params_;
  Constraint constraint_;

  // Scratch of the last evaluation, so no call allocates; one thread per instance.
  mutable Eigen::VectorXd q_;
  mutable Eigen::VectorXd d_;
  mutable int argmax_q_ = 0;
  mutable int argmin_d_ = 0;
  mutable int zero_count_ = 0;
  mutable double sum_ratio_ = 0;  // S = sum_i d_min / d_i
  mutable double spread_ = 0;     // T = sum_{i != k} (q_i - q_k) / d_i, k = argmin d
};

}  // namespace skygraph::fa
