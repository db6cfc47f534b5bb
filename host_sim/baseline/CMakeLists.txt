# The baseline estimator (the product's filter without the equal-ratio normalisation) and the host replay
# path that runs it, or the product's estimator, on an input log and writes output frames for mu_eval.
add_library(mu_baseline_estimator INTERFACE)
target_include_directories(mu_baseline_estimator INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mu_baseline_estimator INTERFACE mu_estimator)

add_library(mu_baseline_replay STATIC
  src/input_conditioning.cpp
  src/output_frames.cpp
  src/replay.cpp)
target_include_directories(mu_baseline_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mu_baseline_replay
  PUBLIC mu_estimator mu_canlog mu_e2e mu_sim_eval
  PRIVATE mu_ecu_codec mu_warnings)

add_executable(mu_baseline mu_baseline.cpp)
target_link_libraries(mu_baseline PRIVATE mu_baseline_estimator mu_baseline_replay mu_sim_eval mu_canlog_stdio
                      mu_calibration_json mu_warnings)
install(TARGETS mu_baseline RUNTIME DESTINATION bin)
