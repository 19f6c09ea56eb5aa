# skygraph-plot: figures of a sweep for papers and the report (skygraph-run report starts it
# from beside its own binary, as skygraph-run itself has no Qt).
add_executable(skygraph-plot main.cpp)
target_link_libraries(skygraph-plot PRIVATE skygraph_plots)
