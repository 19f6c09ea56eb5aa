#include "engine/core/core_nodes.h"

#include "engine/run/episode_loop.h"

namespace skygraph {

void registerCoreNodes(NodeRegistry& registry) { registry.add<EpisodeLoop>(); }

}  // namespace skygraph
