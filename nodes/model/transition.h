// One action's experience as a learner or an environment hands it to a model: x_n, phi(x_n),
// u_n, R_n, x_{n+1}, phi(x_{n+1}) (algorithm 3, lines 7-14). Sent synchronously through a signal,
// so the pointers only live for the call; a null vector is one the sender does not know.
#pragma once

#include <Eigen/Core>

#include "engine/core/types.h"

namespace skygraph::model {

struct Transition {
  const Eigen::VectorXd* x = nullptr;         // x_n
  const Eigen::VectorXd* phi = nullptr;       // phi(x_n)
  int action = -1;                            // a_n
  double reward = 0;                          // R_n, the action's summed rewards
  const Eigen::VectorXd* x_next = nullptr;    // x_{n+1}
  const Eigen::VectorXd* phi_next = nullptr;  // phi(x_{n+1}), also when x_{n+1} is terminal
  bool terminal = false;                      // x_{n+1} ended the episode (goal, out of plane)
  double td_error = 0;                        // delta_n of the learner's update (line 10)
  const Eigen::VectorXd* u = nullptr;         // u_n, the wire's U when the action is continuous
};

}  // namespace skygraph::model

SKYGRAPH_TYPE(skygraph::model::Transition, "transition",
              "One action's experience (x, phi, a, R, x', phi'), for models and planners.");
