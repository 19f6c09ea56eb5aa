find_package(GTest REQUIRED)
include(GoogleTest)

# Test code is compiled at -O1: it is not where the time goes when the tests run (the libraries
# they test keep the build's -O3), and a quarter of the build's time is compiling it.
set(SKYGRAPH_TEST_OPT $<$<CONFIG:Release>:-O1>)

# One test executable per folder of the source tree, as the tests mirror it.
function(skygraph_test_suite name)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${ARGN})
  add_executable(${name} ${sources})
  target_compile_options(${name} PRIVATE ${SKYGRAPH_TEST_OPT})
  target_link_libraries(${name} PRIVATE skygraph_nodes skygraph_render GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SKYGRAPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    SKYGRAPH_RUN_BINARY="$<TARGET_FILE:skygraph-run>")
  add_dependencies(${name} skygraph-run)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

skygraph_test_suite(engine_tests ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp)
# The report draws its figures with skygraph-plot, built with the app beside skygraph-run.
if(TARGET skygraph-plot)
  add_dependencies(engine_tests skygraph-plot)
  target_compile_definitions(engine_tests PRIVATE SKYGRAPH_HAVE_PLOT=1)
endif()
skygraph_test_suite(nodes_tests ${CMAKE_CURRENT_SOURCE_DIR}/nodes/*.cpp)
skygraph_test_suite(sims_tests ${CMAKE_CURRENT_SOURCE_DIR}/sims/*.cpp)
skygraph_test_suite(graphs_tests ${CMAKE_CURRENT_SOURCE_DIR}/graphs/*.cpp)
# The servo bus against its simulator on a pty, in-process and as child processes.
skygraph_test_suite(drivers_tests ${CMAKE_CURRENT_SOURCE_DIR}/drivers/*.cpp)
target_link_libraries(drivers_tests PRIVATE skygraph_busim skygraph_busim_spider)
target_compile_definitions(drivers_tests PRIVATE SKYGRAPH_BUSIM_BINARY="$<TARGET_FILE:skygraph-busim>")
add_dependencies(drivers_tests skygraph-busim)

# MPI sweeps under mpirun: only where the build has MPI and mpirun is found.
if(SKYGRAPH_MPI AND MPIEXEC_EXECUTABLE)
  skygraph_test_suite(cluster_tests ${CMAKE_CURRENT_SOURCE_DIR}/cluster/*.cpp)
  target_compile_definitions(cluster_tests PRIVATE SKYGRAPH_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()
if(SKYGRAPH_MPI)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/engine/sweep_test.cpp
                              PROPERTIES COMPILE_DEFINITIONS SKYGRAPH_BUILT_WITH_MPI)
endif()

add_subdirectory(bench)

# A sweep's Slurm script run by a Slurm this test starts on localhost (or, where none can be
# started, each array task in turn). Its own waits end well before the timeout, so its trap
# always stops the daemons.
add_test(NAME cluster.slurm_sweep
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_sweep.sh
                 $<TARGET_FILE:skygraph-run> ${CMAKE_SOURCE_DIR})
set_tests_properties(cluster.slurm_sweep PROPERTIES TIMEOUT 300)

# The app's QtTest suites, one executable per file, on Qt's offscreen platform.
if(SKYGRAPH_BUILD_APP)
  file(GLOB_RECURSE app_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*_test.cpp)
  foreach(src ${app_tests})
    get_filename_component(name ${src} NAME_WE)
    add_executable(app_${name} ${src})
    target_compile_options(app_${name} PRIVATE ${SKYGRAPH_TEST_OPT})
    target_link_libraries(app_${name} PRIVATE skygraph_app Qt6::Test)
    set_target_properties(app_${name} PROPERTIES AUTOMOC ON)
    target_compile_definitions(app_${name} PRIVATE
      SKYGRAPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      SKYGRAPH_APP_BINARY="$<TARGET_FILE:skygraph>"
      SKYGRAPH_RUN_BINARY="$<TARGET_FILE:skygraph-run>"
      SKYGRAPH_PLOT_BINARY="$<TARGET_FILE:skygraph-plot>")
    add_dependencies(app_${name} skygraph-run skygraph-plot)
    add_test(NAME app.${name} COMMAND app_${name})
    set_tests_properties(app.${name} PROPERTIES
      ENVIRONMENT "QT_QPA_PLATFORM=offscreen;XDG_RUNTIME_DIR=/tmp;HOME=${CMAKE_BINARY_DIR}/app-test-home"
      TIMEOUT 300)
  endforeach()

  # Random actions through the real window, replayable by seed (see tests/app/monkey). A few
  # fixed seeds here; the sanitizer job in .ci/run runs more steps.
  add_executable(app_monkey ${CMAKE_CURRENT_SOURCE_DIR}/app/monkey/app_monkey.cpp)
  target_link_libraries(app_monkey PRIVATE skygraph_app Qt6::Test)
  target_compile_definitions(app_monkey PRIVATE SKYGRAPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  foreach(seed 1 2 3)
    add_test(NAME app.monkey.seed${seed} COMMAND app_monkey --seed ${seed} --steps 400)
    set_tests_properties(app.monkey.seed${seed} PROPERTIES
      ENVIRONMENT "QT_QPA_PLATFORM=offscreen;XDG_RUNTIME_DIR=/tmp;HOME=${CMAKE_BINARY_DIR}/app-test-home"
      TIMEOUT 600)
  endforeach()
endif()
