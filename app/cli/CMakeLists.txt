# skygraph-run: the headless composition root. Qt-free, and built with or without the workbench.
add_executable(skygraph-run main.cpp bus_command.cpp operator_keys.cpp)
target_link_libraries(skygraph-run PRIVATE skygraph_nodes skygraph_render skygraph_dynamixel)
if(SKYGRAPH_MPI)
  target_link_libraries(skygraph-run PRIVATE skygraph_sweep_mpi)
endif()
