# The workbench: Qt 6 Widgets and QCustomPlot. The GUI edits graphs and draws what the engine
# publishes; it computes no learning update.
set(CMAKE_AUTOMOC ON)

# The plots (learning curves, probes, a sweep's figure) need Qt and QCustomPlot but none of the
# app's windows: the workbench and skygraph-plot share them.
file(GLOB plot_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plots/*.cpp)
add_library(skygraph_plots STATIC ${plot_sources})
target_compile_definitions(skygraph_plots PUBLIC QCUSTOMPLOT_USE_LIBRARY QT_NO_EMIT)
target_link_libraries(skygraph_plots PUBLIC skygraph_engine
  Qt6::Widgets Qt6::Svg Qt6::PrintSupport QCustomPlotQt6::QCustomPlotQt6)

add_library(skygraph_app STATIC
  document/graph_document.cpp
  document/commands.cpp
  document/composites.cpp
  document/graph_params.cpp
  document/graph_shape.cpp
  document/preserving_json.cpp
  inspector/inspector.cpp
  run/run_controller.cpp
  run/maze_sampler.cpp
  run/probes.cpp
  run/sweep_follower.cpp
  window/main_window.cpp
  window/composite_editor.cpp
  window/start_page.cpp
  help/node_help.cpp
)
file(GLOB app_view_sources CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/canvas/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/maze/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/robot/*.cpp)
target_sources(skygraph_app PRIVATE ${app_view_sources})
# The engine's Signal::emit() is a method; Qt's `emit` keyword macro would erase it.
target_compile_definitions(skygraph_app PUBLIC QCUSTOMPLOT_USE_LIBRARY QT_NO_EMIT)
# Where File > Open and the start page find the shipped graphs when run from the build tree.
target_compile_definitions(skygraph_app PRIVATE SKYGRAPH_GRAPHS_DIR="${CMAKE_SOURCE_DIR}/graphs")
target_link_libraries(skygraph_app PUBLIC skygraph_plots skygraph_nodes skygraph_render
  Qt6::Widgets Qt6::Svg Qt6::PrintSupport QCustomPlotQt6::QCustomPlotQt6)

add_executable(skygraph main.cpp)
target_link_libraries(skygraph PRIVATE skygraph_app)
add_subdirectory(plot)
