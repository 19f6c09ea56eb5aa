// Every node type this build has: the engine's own, the nodes/ folders' and the sims'.
#pragma once

#include "engine/core/registry.h"

namespace skygraph {

void registerAllNodes(NodeRegistry& registry);

}  // namespace skygraph
