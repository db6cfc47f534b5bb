# Evaluator and baseline tests. GoogleTest names get the "eval." prefix: `ctest -R '^eval\.'`.

function(mu_add_eval_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main mu_warnings)
  gtest_discover_tests(${name} TEST_PREFIX eval. DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 600)
endfunction()

mu_add_eval_gtest(eval_metrics_test SOURCES metrics_test.cpp LIBS mu_sim_eval)
mu_add_eval_gtest(eval_io_test SOURCES io_test.cpp LIBS mu_sim_eval mu_ecu_codec mu_e2e mu_canlog)
mu_add_eval_gtest(eval_plot_test SOURCES plot_test.cpp LIBS mu_sim_eval)
mu_add_eval_gtest(eval_baseline_test SOURCES baseline_test.cpp LIBS mu_baseline_estimator mu_plant)
mu_add_eval_gtest(eval_replay_test SOURCES replay_test.cpp
  LIBS mu_baseline_estimator mu_baseline_replay mu_sim_eval mu_sim_scenario mu_ecu_codec mu_e2e mu_canlog)
target_compile_definitions(eval_replay_test PRIVATE MU_SCENARIO_LIBRARY_DIR="${MU_SCENARIO_LIBRARY_DIR}")

# mu_eval and mu_baseline as programs: files in, table or frames out, errors and exit codes.
mu_add_eval_gtest(eval_cli_test SOURCES cli_test.cpp LIBS mu_sim_eval mu_ecu_codec mu_e2e mu_canlog)
target_compile_definitions(eval_cli_test PRIVATE MU_EVAL_EXE="$<TARGET_FILE:mu_eval>"
                           MU_BASELINE_EXE="$<TARGET_FILE:mu_baseline>")
add_dependencies(eval_cli_test mu_eval mu_baseline)
