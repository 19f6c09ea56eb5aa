#include "nodes/register_all.h"

#include "engine/core/core_nodes.h"
#include "nodes/action/dcob_node.h"
#include "nodes/action/grid_node.h"
#include "nodes/action/radial_node.h"
#include "nodes/bf/dynamics_allocation_node.h"
#include "nodes/bf/ngnet_node.h"
#include "nodes/fa/fa_nodes.h"
#include "nodes/ls/ls_fusion_node.h"
#include "nodes/model/line1d_test_node.h"
#include "nodes/model/model_nodes.h"
#include "nodes/rl/dyna_mg_node.h"
#include "nodes/rl/fitted_q_node.h"
#include "nodes/rl/q_lambda_node.h"
#include "nodes/rl/tabular_q.h"
#include "nodes/util/counter.h"
#include "nodes/util/mtest.h"
#include "nodes/util/random_actions.h"
#include "nodes/util/repeater.h"
#include "sims/bioloid/bioloid_dof.h"
#include "sims/bioloid/bioloid_node.h"
#include "sims/bioloid/bioloid_task.h"
#include "sims/chain_walk/chain_walk.h"
#include "sims/humanoid/dof_node.h"
#include "sims/humanoid/humanoid_node.h"
#include "sims/humanoid/humanoid_task.h"
#include "sims/maze2d/maze2d_node.h"

namespace skygraph {

void registerAllNodes(NodeRegistry& r) {
  registerCoreNodes(r);
  r.add<Counter>();
  r.add<Repeater>();
  r.add<MTest>();
  r.add<TabularQ>();
  r.add<ChainWalk>();
  r.add<NGnetNode>();
  r.add<DynamicsAllocationNode>();
  r.add<Maze2D>();
  r.add<HumanoidNode>();
  r.add<HumanoidDoFNode>();
  r.add<HumanoidTaskNode>();
  r.add<BioloidNode>();
  r.add<BioloidDoFNode>();
  r.add<BioloidTaskNode>();
  r.add<RandomActions>();
  r.add<LinearQNode>();
  r.add<WireFittingNode>();
  r.add<QLambdaNode>();
  r.add<DynaMGNode>();
  r.add<FittedQIterationNode>();
  r.add<SimpleDynamicsNode>();
  r.add<MixFSDynamicsNode>();
  r.add<RewardModelNode>();
  r.add<Line1DModelTest>();
  r.add<DCOBNode>();
  r.add<WFDCOBNode>();
  r.add<RadialActionsNode>();
  r.add<RadialWiresNode>();
  r.add<GridActionsNode>();
  r.add<GridWiresNode>();
  r.add<LSFusionNode>();
}

}  // namespace skygraph
