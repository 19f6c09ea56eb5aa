add_library(skygraph_nodes
  register_all.cpp
  rl/tabular_q.cpp
  bf/ngnet.cpp
  bf/ngnet_node.cpp
  bf/bf_file.cpp
  bf/spring_damper.cpp
  bf/spring_damper_cache.cpp
  bf/covariance_floor.cpp
  bf/em_ngnet.cpp
  bf/dynamics_allocation_node.cpp
  fa/linear_q.cpp
  fa/wire_fitting.cpp
  fa/selection.cpp
  fa/fa_nodes.cpp
  rl/peng_q_lambda.cpp
  rl/q_lambda_node.cpp
  rl/mg_sweeping.cpp
  rl/dyna_mg_node.cpp
  rl/fitted_q.cpp
  rl/fitted_q_node.cpp
  model/feature_dynamics.cpp
  model/reward_model.cpp
  model/model_files.cpp
  model/model_nodes.cpp
  model/line1d_test_node.cpp
  action/bftrans.cpp
  action/dcob.cpp
  action/radial_actions.cpp
  action/grid_actions.cpp
  action/dcob_node.cpp
  action/radial_node.cpp
  action/grid_node.cpp
  ls/reward_statistics.cpp
  ls/ucb_boltzmann.cpp
  ls/behavior.cpp
  ls/ls_fusion.cpp
  ls/transfer.cpp
  ls/ls_fusion_node.cpp
)
target_link_libraries(skygraph_nodes PUBLIC skygraph_engine skygraph_sims)

# The spring-damper allocation is a few seconds of pure arithmetic on Eigen matrices in a release
# build, and about a minute under AddressSanitizer: the monkey test (.ci/sanitize) would spend most
# of its time there at every sprdmp graph it opens. Its own tests cover it; the sanitizer build
# leaves it uninstrumented so the monkey's time goes to the app.
if(SKYGRAPH_SANITIZE OR SKYGRAPH_FUZZ)
  set(uninstrumented -fno-sanitize=all)
  if(SKYGRAPH_FUZZ)  # clang only: libFuzzer's coverage
    list(APPEND uninstrumented -fno-sanitize-coverage=trace-pc-guard,trace-cmp,indirect-calls)
  endif()
  set_source_files_properties(bf/spring_damper.cpp PROPERTIES COMPILE_OPTIONS "${uninstrumented}")
endif()
