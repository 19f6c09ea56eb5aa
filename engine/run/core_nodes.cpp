#include "engine/core/core_nodes.h"

#include "engine/run/episode_loop.h"

namespace skygraph {

void registerCoreNodes(NodeRegistry& registry) {
  // The engine's own value types are listed even before a node uses them.
  TypeRegistry& types = TypeRegistry::instance();
  for (TypeId t : {typeOf<Trigger>(), typeOf<double>(), typeOf<int>(), typeOf<bool>(),
                   typeOf<std::string>(), typeOf<Eigen::VectorXd>(), typeOf<Eigen::MatrixXd>(),
                   typeOf<std::vector<double>>(), typeOf<ActionIndex>(), typeOf<EpisodeInfo>(),
                   typeOf<StepInfo>(), typeOf<EpisodeResult>(), typeOf<EpisodeEnd>()})
    types.add(t);
  registry.add<EpisodeLoop>();
}

}  // namespace skygraph
