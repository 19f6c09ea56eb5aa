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
  core/cancel_check.cpp
  file/json_source.cpp
  file/problems.cpp
  file/graph_file.cpp
  file/input_file.cpp
  run/episode_loop.cpp
  run/atomic_file.cpp
  run/checkpoint.cpp
  run/run_directory.cpp
  run/episodes_csv.cpp
  run/run_recorder.cpp
  run/runner.cpp
  run/core_nodes.cpp
  run/operator_controls.cpp
  sweep/slurm_time.cpp
  sweep/sweep_file.cpp
  sweep/sweep_directory.cpp
  sweep/run_transfer.cpp
  sweep/sweep_runner.cpp
  sweep/sweep_summary.cpp
  sweep/sweep_worker.cpp
  sweep/sweep_report.cpp
)
target_link_libraries(skygraph_engine PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)

# Only with MPI: the rest of the engine (and the local sweep) builds without it.
if(SKYGRAPH_MPI)
  add_library(skygraph_sweep_mpi sweep/sweep_mpi.cpp)
  target_link_libraries(skygraph_sweep_mpi PUBLIC skygraph_engine MPI::MPI_C)
  target_compile_definitions(skygraph_sweep_mpi PUBLIC SKYGRAPH_HAVE_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
endif()
