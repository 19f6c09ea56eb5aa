add_library(skygraph_sims
  chain_walk/chain_walk.cpp
  maze2d/maze2d_node.cpp
  maze2d/maze2d_world.cpp
)
target_link_libraries(skygraph_sims PUBLIC skygraph_engine)
