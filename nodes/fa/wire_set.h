// What an action node tells a wire-fitting approximator about its control wires: how many, of
// what dimension, where each starts (e.g. eq. 4.10) and the region it must stay in (eq. 4.11).
#pragma once

#include <Eigen/Core>
#include <functional>

#include "engine/core/types.h"

namespace skygraph::fa {

struct WireSet {
  int count = 0;
  int dimension = 0;
  std::function<void(int wire, Eigen::Ref<Eigen::VectorXd> U)> initialize;
  std::function<void(int wire, Eigen::Ref<Eigen::VectorXd> U)> constrain;  // may be empty
};

}  // namespace skygraph::fa

SKYGRAPH_TYPE(skygraph::fa::WireSet, "wire_set",
              "Control wires of an action space: count, dimension, initial U_i and constraints.");
