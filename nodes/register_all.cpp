#include "nodes/register_all.h"

#include "engine/core/core_nodes.h"
#include "nodes/rl/tabular_q.h"
#include "nodes/util/counter.h"
#include "nodes/util/mtest.h"
#include "nodes/util/repeater.h"
#include "sims/chain_walk/chain_walk.h"

namespace skygraph {

void registerAllNodes(NodeRegistry& r) {
  registerCoreNodes(r);
  r.add<Counter>();
  r.add<Repeater>();
  r.add<MTest>();
  r.add<TabularQ>();
  r.add<ChainWalk>();
}

}  // namespace skygraph
