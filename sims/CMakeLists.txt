# ODE (double precision) for the robots, OSMesa and libpng for offscreen pictures.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)

add_library(skygraph_sims
  chain_walk/chain_walk.cpp
  maze2d/maze2d_world.cpp
  maze2d/maze2d_node.cpp
  humanoid/humanoid_model.cpp
  humanoid/humanoid_node.cpp
  humanoid/dof_config.cpp
  humanoid/dof_node.cpp
  humanoid/humanoid_task.cpp
  render/gl_api.cpp
  render/renderer.cpp
  render/bitmap_font.cpp
  render/png.cpp
  render/render_run.cpp
)
target_link_libraries(skygraph_sims PUBLIC skygraph_engine PkgConfig::ODE PkgConfig::OSMESA PkgConfig::PNG)
