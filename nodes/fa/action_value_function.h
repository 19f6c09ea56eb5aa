// The interface a learner (Peng's Q(lambda), nodes/rl) uses to learn any action value function
// Q(x, u) over a feature vector phi(x): a linear one over discrete actions (LFA-NGnet, section
// 2.2.1) or wire-fitting over continuous actions (section 2.2.2). Parameters are one flat vector
// theta so that a generic learner can keep an eligibility trace of the same shape.
#pragma once

#include <Eigen/Core>

namespace skygraph::fa {

// An action as the learner saw it: a discrete index, or a continuous vector (wire-fitting).
struct ActionRef {
  int index = -1;                          // the chosen action (LFA) or control wire (WF)
  const Eigen::VectorXd* value = nullptr;  // the continuous action u (WF); null for LFA
};

class ActionValueFunction {
 public:
  virtual ~ActionValueFunction() = default;

  virtual Eigen::Index featureSize() const = 0;
  virtual Eigen::Index parameterSize() const = 0;
  // Discrete choices a selection rule picks from: actions (LFA) or control wires (WF).
  virtual int choiceCount() const = 0;
  // values(i): Q(x, a_i) for LFA, q_i(x) for wire-fitting (eqs. 2.5 and 2.8 select on these).
  virtual void choiceValues(const Eigen::VectorXd& phi, Eigen::VectorXd& values) const = 0;
  // V(x) = max_u Q(x, u).
  virtual double maxValue(const Eigen::VectorXd& phi) const = 0;
  // Q(x, u) of the action taken.
  virtual double value(const Eigen::VectorXd& phi, const ActionRef& a) const = 0;
  // target += scale * grad_theta Q(x, u); target has parameterSize() elements.
  virtual void addGradient(const Eigen::VectorXd& phi, const ActionRef& a, double scale,
                           Eigen::VectorXd& target) const = 0;
  virtual Eigen::VectorXd& parameters() = 0;
  virtual const Eigen::VectorXd& parameters() const = 0;
  // Called after every change of parameters(): wire-fitting's constraints (eq. 4.11) live here.
  virtual void afterUpdate() {}
  // Whether replacing traces apply (section 2.1.1: linear approximators only).
  virtual bool isLinear() const = 0;
  // Size of a continuous action (wire-fitting's U_i); 0 for a discrete action set.
  virtual Eigen::Index actionDimension() const { return 0; }
  // The continuous action choice i stands for (wire-fitting: U_i); unused when discrete.
  virtual void choiceAction(int /*i*/, Eigen::VectorXd& /*u*/) const {}
};

}  // namespace skygraph::fa
