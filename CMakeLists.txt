cmake_minimum_required(VERSION 3.22)
project(SkyGraph VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SKYGRAPH_WERROR "Treat warnings as errors" ON)
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
# GCC 12 false positives: designated initializers (PR 96868) and std::string at -O3 (PR 105329).
add_compile_options(-Wno-missing-field-initializers)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()

# The graph loader and the checkpoint reader under libFuzzer (tests/fuzz): configure a separate
# build with CC=clang CXX=clang++ -DSKYGRAPH_FUZZ=ON -DSKYGRAPH_BUILD_APP=OFF.
option(SKYGRAPH_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(SKYGRAPH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SKYGRAPH_FUZZ needs clang (libFuzzer)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SKYGRAPH_WERROR)
  add_compile_options(-Werror)
endif()

# A sanitizer build for CI and bug hunts: -DSKYGRAPH_SANITIZE=address (with UBSan too), or
# "undefined" alone. Use-after-free shows even where it does not crash.
set(SKYGRAPH_SANITIZE "" CACHE STRING "Sanitizer build: address or undefined (empty: none)")
if(SKYGRAPH_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(SKYGRAPH_SANITIZE STREQUAL "undefined")
  add_compile_options(-fsanitize=undefined -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=undefined)
elseif(NOT SKYGRAPH_SANITIZE STREQUAL "")
  message(FATAL_ERROR "SKYGRAPH_SANITIZE must be address, undefined or empty, not '${SKYGRAPH_SANITIZE}'")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)

# MPI sweeps (`skygraph-run sweep FILE --mpi`), on when MPI is found (Debian: libopenmpi-dev).
enable_language(C)  # FindMPI checks its C component with the C compiler
find_package(MPI COMPONENTS C QUIET)
option(SKYGRAPH_MPI "Build MPI sweeps (skygraph-run sweep --mpi); needs MPI" ${MPI_C_FOUND})
if(SKYGRAPH_MPI AND NOT MPI_C_FOUND)
  message(FATAL_ERROR "SKYGRAPH_MPI is ON but no MPI was found: install libopenmpi-dev and openmpi-bin, or configure with -DSKYGRAPH_MPI=OFF")
endif()

include_directories(${CMAKE_SOURCE_DIR})

add_subdirectory(engine)
add_subdirectory(sims)
add_subdirectory(nodes)
add_subdirectory(drivers)
# The headless CLI composes every node and simulator; it needs no Qt, so it builds without the app.
add_subdirectory(app/cli)

option(SKYGRAPH_BUILD_APP "Build the Qt workbench (needs Qt 6 and QCustomPlot)" ON)
if(SKYGRAPH_BUILD_APP)
  find_package(Qt6 6.2 REQUIRED COMPONENTS Widgets Svg PrintSupport Test)
  find_package(QCustomPlotQt6 REQUIRED)
  add_subdirectory(app)
endif()

enable_testing()
add_subdirectory(tests)
if(SKYGRAPH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
