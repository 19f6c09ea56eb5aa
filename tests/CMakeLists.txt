find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per folder of the source tree, as the tests mirror it.
function(skygraph_test_suite name)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${ARGN})
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE skygraph_nodes GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SKYGRAPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    SKYGRAPH_RUN_BINARY="$<TARGET_FILE:skygraph-run>")
  add_dependencies(${name} skygraph-run)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

skygraph_test_suite(engine_tests ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp)
skygraph_test_suite(nodes_tests ${CMAKE_CURRENT_SOURCE_DIR}/nodes/*.cpp)
skygraph_test_suite(sims_tests ${CMAKE_CURRENT_SOURCE_DIR}/sims/*.cpp)
skygraph_test_suite(graphs_tests ${CMAKE_CURRENT_SOURCE_DIR}/graphs/*.cpp)

add_subdirectory(bench)
