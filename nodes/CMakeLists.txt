add_library(skygraph_nodes
  register_all.cpp
  rl/tabular_q.cpp
  bf/ngnet.cpp
  bf/ngnet_node.cpp
)
target_link_libraries(skygraph_nodes PUBLIC skygraph_engine skygraph_sims)
