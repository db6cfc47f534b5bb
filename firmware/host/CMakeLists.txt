# mu_ecu: the ECU application on a Linux host, live on SocketCAN or offline on a candump log.

add_library(mu_ecu_host STATIC command_line.cpp status_line.cpp replay_session.cpp trace_writer.cpp live_session.cpp
            output_file.cpp)
target_include_directories(mu_ecu_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mu_ecu_host
  PUBLIC mu_firmware_app mu_hal_replay mu_hal_socketcan mu_canlog_stdio
  PRIVATE mu_warnings)

add_executable(mu_ecu main.cpp)
target_link_libraries(mu_ecu PRIVATE mu_ecu_host mu_calibration_json mu_warnings)
install(TARGETS mu_ecu RUNTIME DESTINATION bin)

# The same program linked statically, for the QEMU vcan HIL (tests/hil), whose initramfs has no C++ runtime.
# The sanitizer runtimes cannot be linked statically, so sanitizer builds leave it (and the HIL) out.
if(NOT MU_SANITIZE)
  add_executable(mu_ecu_static main.cpp)
  target_link_libraries(mu_ecu_static PRIVATE mu_ecu_host mu_calibration_json mu_warnings)
  target_link_options(mu_ecu_static PRIVATE -static)
endif()

# Replay throughput on the 10-minute cruise: `cmake --build <dir> --target mu_replay_benchmark_cruise`.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(mu_replay_benchmark replay_benchmark.cpp)
  target_link_libraries(mu_replay_benchmark PRIVATE mu_ecu_host benchmark::benchmark mu_warnings)

  set(cruise_dir ${CMAKE_CURRENT_BINARY_DIR}/benchmark)
  set(cruise_log ${cruise_dir}/highway_cruise_10min_consistent.log)
  add_custom_command(
    OUTPUT ${cruise_log}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cruise_dir}
    COMMAND $<TARGET_FILE:mu_sim> ${PROJECT_SOURCE_DIR}/host_sim/scenario/library/highway_cruise_10min.json
            --road-mode consistent --out-dir ${cruise_dir}
    DEPENDS mu_sim ${PROJECT_SOURCE_DIR}/host_sim/scenario/library/highway_cruise_10min.json
    COMMENT "mu_sim: the 10-minute cruise log for the replay benchmark"
    VERBATIM)
  add_custom_target(mu_replay_benchmark_cruise
    COMMAND mu_replay_benchmark ${cruise_log}
    DEPENDS mu_replay_benchmark ${cruise_log}
    USES_TERMINAL
    VERBATIM)
endif()
