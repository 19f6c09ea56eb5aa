add_library(skygraph_engine
  core/types.cpp
  core/rng.cpp
  core/json_value.cpp
  core/param.cpp
  core/port.cpp
  core/module.cpp
  core/link_check.cpp
  core/registry.cpp
  core/graph.cpp
  file/json_source.cpp
  file/problems.cpp
  file/graph_file.cpp
  file/input_file.cpp
  run/episode_loop.cpp
  run/atomic_file.cpp
  run/checkpoint.cpp
  run/run_directory.cpp
  run/run_recorder.cpp
  run/runner.cpp
  run/core_nodes.cpp
  sweep/sweep_file.cpp
  sweep/sweep_runner.cpp
  sweep/sweep_summary.cpp
)
target_link_libraries(skygraph_engine PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)

add_executable(skygraph-run cli/main.cpp)
target_link_libraries(skygraph-run PRIVATE skygraph_nodes)
