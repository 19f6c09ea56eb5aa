// Peng's Q(lambda) (Peng and Williams 1994), eq. 2.1, over any action value function: the
// learner of every experiment in chapters 4 and 6.
#pragma once

#include <Eigen/Core>
#include <array>

#include "nodes/fa/action_value_function.h"

namespace skygraph::rl {

// How eq. 2.1d keeps the trace. Section 2.1.1 applies replacing traces to a linear Q only, so
// with a nonlinear one (isLinear() false, e.g. wire-fitting) both replacing kinds accumulate.
enum class TraceKind {
  // Tr <- min(gamma lambda (Tr + grad Q), trace_max) per element: "replacing applied after each
  // update of the trace" as SkyAI implemented it (TraceMax = 1), so the thesis's runs.
  Replacing,
  // Tr <- gamma lambda max(Tr, grad Q) per element: Singh and Sutton (1996), a visited feature's
  // trace set to its value instead of incremented (to 1 for binary features).
  ReplacingMax,
  // eq. 2.1d as written.
  Accumulating,
};

// When Q_n(x_n, u_n), V_n(x_n) and grad Q_n(x_n, u_n) of eq. 2.1 are taken. V_n(x_{n+1}) is
// always taken at update().
enum class ValueTiming {
  // At update(), with theta_n: eq. 2.1 as written.
  Now,
  // At chose(), when u_n was selected, as SkyAI did; one update older than theta_n when the
  // caller, like SkyAI, chooses u_{n+1} before updating for u_n.
  AtSelection,
};

struct PengQLambdaConfig {
  double gamma = 0.9;  // section 4.5.1
  double lambda = 0.9;
  TraceKind trace = TraceKind::Replacing;
  double trace_max = 1.0;  // for TraceKind::Replacing
  ValueTiming timing = ValueTiming::Now;
};

class PengQLambda {
 public:
  // afv must outlive this learner and keep its parameterSize(). Throws std::invalid_argument
  // unless gamma and lambda are in [0, 1] and trace_max > 0.
  explicit PengQLambda(fa::ActionValueFunction& afv, PengQLambdaConfig config = {});

  const PengQLambdaConfig& config() const { return config_; }

  // Tr_0 = 0; forgets choices recorded by chose().
  void startEpisode();

  // To be called when u_n is selected at x_n. Under ValueTiming::AtSelection it records
  // Q(x_n, u_n), V(x_n) and grad Q(x_n, u_n) with the current theta; under Now it does nothing.
  // Up to two choices may wait, so it can come before or after the update of u_{n-1}; a third
  // throws std::logic_error.
  void chose(const Eigen::VectorXd& phi_n, const fa::ActionRef& a_n);

  // eqs. 2.1a-d for u_n taken at x_n, which earned R_n and led to x_{n+1} (phi_next; null when
  // x_{n+1} is terminal, whose value is 0), then afv.afterUpdate(). Under AtSelection the
  // values are the oldest waiting chose()'s, and phi_n is not read; throws std::logic_error if
  // none waits or its action index differs from a_n's. Does not allocate.
  void update(const Eigen::VectorXd& phi_n, const fa::ActionRef& a_n, double reward,
              const Eigen::VectorXd* phi_next, double alpha);

  const Eigen::VectorXd& trace() const { return trace_; }
  // e'_n of eq. 2.1b at the last update: the TD error of the action taken.
  double tdError() const { return td_error_; }

 private:
  struct Choice {
    int index = -1;
    double q = 0;
    double v = 0;
    Eigen::VectorXd gradient;
  };

  void updateTrace(const Eigen::VectorXd& gradient);
  void updateLinearTrace(const Eigen::VectorXd& phi_n, const fa::ActionRef& a_n);

  fa::ActionValueFunction& afv_;
  PengQLambdaConfig config_;
  Eigen::VectorXd trace_;
  Eigen::VectorXd gradient_;
  std::array<Choice, 2> waiting_;
  int oldest_ = 0;
  int waiting_count_ = 0;
  double td_error_ = 0;
};

}  // namespace skygraph::rl
