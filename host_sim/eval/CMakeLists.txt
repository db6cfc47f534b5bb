# The scenario evaluator's library: truth CSV and ECU output log readers, metrics, results table, plots.
# Host only (std containers, exceptions for unusable inputs, fork/exec of gnuplot).
add_library(mu_sim_eval STATIC
  src/csv_table.cpp
  src/truth_series.cpp
  src/output_log.cpp
  src/fault_list.cpp
  src/metrics.cpp
  src/results.cpp
  src/plot.cpp
  src/progress.cpp)
target_include_directories(mu_sim_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mu_sim_eval
  PUBLIC mu_canlog
  PRIVATE mu_canlog_stdio mu_ecu_codec mu_e2e mu_warnings)
