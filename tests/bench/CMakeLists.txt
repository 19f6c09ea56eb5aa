# Benchmarks print their figures; they are built with the tests but not run by ctest.
add_executable(bench_comm bench_comm.cpp)
target_link_libraries(bench_comm PRIVATE skygraph_nodes)
target_compile_definitions(bench_comm PRIVATE SKYGRAPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(bench_maze2d bench_maze2d.cpp)
target_link_libraries(bench_maze2d PRIVATE skygraph_nodes)
target_compile_definitions(bench_maze2d PRIVATE SKYGRAPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

if(SKYGRAPH_BUILD_APP)
  add_executable(bench_canvas bench_canvas.cpp)
  set_target_properties(bench_canvas PROPERTIES AUTOMOC ON)
  target_link_libraries(bench_canvas PRIVATE skygraph_app Qt6::Test)
  target_compile_definitions(bench_canvas PRIVATE SKYGRAPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

add_executable(bench_humanoid bench_humanoid.cpp)
target_link_libraries(bench_humanoid PRIVATE skygraph_nodes skygraph_render)
target_compile_definitions(bench_humanoid PRIVATE SKYGRAPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(bench_load bench_load.cpp)
target_link_libraries(bench_load PRIVATE skygraph_nodes)

add_executable(bench_startup bench_startup.cpp)
target_compile_definitions(bench_startup PRIVATE
  SKYGRAPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SKYGRAPH_RUN_BINARY="$<TARGET_FILE:skygraph-run>")
add_dependencies(bench_startup skygraph-run)

add_executable(bench_sweep bench_sweep.cpp)
target_link_libraries(bench_sweep PRIVATE skygraph_nodes)
target_compile_definitions(bench_sweep PRIVATE
  SKYGRAPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SKYGRAPH_RUN_BINARY="$<TARGET_FILE:skygraph-run>")
add_dependencies(bench_sweep skygraph-run)
if(SKYGRAPH_MPI AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(bench_sweep PRIVATE SKYGRAPH_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()

add_executable(bench_models bench_models.cpp)
target_link_libraries(bench_models PRIVATE skygraph_nodes)

add_executable(bench_bioloid bench_bioloid.cpp)
target_link_libraries(bench_bioloid PRIVATE skygraph_busim skygraph_busim_spider)
