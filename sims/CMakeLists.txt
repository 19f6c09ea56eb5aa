# ODE (double precision) for the robots; OSMesa and libpng for offscreen pictures.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(OSMESA REQUIRED osmesa)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)

add_library(skygraph_sims
  chain_walk/chain_walk.cpp
  maze2d/maze2d_world.cpp
  maze2d/maze2d_node.cpp
  ode/ode_world.cpp
  humanoid/humanoid_model.cpp
  humanoid/humanoid_node.cpp
  humanoid/dof_config.cpp
  humanoid/dof_node.cpp
  humanoid/humanoid_task.cpp
  bioloid/spider_model.cpp
  bioloid/ir_filter.cpp
  bioloid/bioloid_node.cpp
  bioloid/bioloid_dof.cpp
  bioloid/bioloid_task.cpp
  bioloid/bioloid_bus.cpp
)
# The Bioloid node's connection "port" speaks through the Dynamixel driver of drivers/.
target_link_libraries(skygraph_sims PUBLIC skygraph_engine skygraph_dynamixel PkgConfig::ODE)

# The renderer, apart from the simulators: they only describe scenes (render/scene_source.h).
add_library(skygraph_render
  render/osmesa_library.cpp
  render/gl_api.cpp
  render/renderer.cpp
  render/bitmap_font.cpp
  render/png.cpp
  render/render_run.cpp
)
target_link_libraries(skygraph_render PUBLIC skygraph_engine PkgConfig::PNG ${CMAKE_DL_LIBS})
# OSMesa's headers only: the renderer opens the library when it first draws, so a process that
# never draws does not load it, nor LLVM with it. It opens the soname a link would record.
target_include_directories(skygraph_render PUBLIC ${OSMESA_INCLUDE_DIRS})
find_library(OSMESA_LIBRARY OSMesa HINTS ${OSMESA_LIBRARY_DIRS} REQUIRED)
execute_process(COMMAND ${CMAKE_OBJDUMP} -p ${OSMESA_LIBRARY} OUTPUT_VARIABLE osmesa_headers)
if(NOT osmesa_headers MATCHES "SONAME +([^ \n]+)")
  message(FATAL_ERROR "cannot read the soname of ${OSMESA_LIBRARY} with ${CMAKE_OBJDUMP}")
endif()
set(SKYGRAPH_OSMESA_SONAME ${CMAKE_MATCH_1} CACHE INTERNAL "The OSMesa file the renderer opens")
target_compile_definitions(skygraph_render PRIVATE SKYGRAPH_OSMESA_SONAME="${SKYGRAPH_OSMESA_SONAME}")
