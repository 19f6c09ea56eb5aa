// Node types that belong to the engine itself.
#pragma once

#include "engine/core/registry.h"

namespace skygraph {

void registerCoreNodes(NodeRegistry& registry);

}  // namespace skygraph
