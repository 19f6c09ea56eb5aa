# libFuzzer targets (SKYGRAPH_FUZZ=ON, clang only); their seed corpus is the shipped graphs, the
# bad-input files and a few checkpoints; crashes found are kept in regressions/.
foreach(name graph_loader_fuzz checkpoint_fuzz)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE skygraph_engine)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
