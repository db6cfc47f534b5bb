# Simulator I/O tests: sensors, frame encoding, fault injection, bus log, scenario files and mu_sim runs.
# GoogleTest names get the "simio." prefix, so `ctest -R '^simio\.'` selects this area.

function(mu_add_simio_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main mu_warnings)
  gtest_discover_tests(${name} TEST_PREFIX simio. DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 600)
endfunction()

mu_add_simio_gtest(simio_sensors_test
  SOURCES random_source_test.cpp input_frames_test.cpp sensor_model_test.cpp fault_bus_test.cpp
  LIBS mu_sim_sensors mu_ecu_codec mu_e2e mu_canlog)

find_package(nlohmann_json 3.10 REQUIRED)
mu_add_simio_gtest(simio_scenario_test
  SOURCES scenario_parser_test.cpp driver_parts_test.cpp
  LIBS mu_sim_scenario nlohmann_json::nlohmann_json)
target_compile_definitions(simio_scenario_test PRIVATE MU_SCENARIO_LIBRARY_DIR="${MU_SCENARIO_LIBRARY_DIR}")

mu_add_simio_gtest(simio_run_test
  SOURCES run_test.cpp
  LIBS mu_sim_scenario mu_ecu_codec mu_e2e mu_canlog)
target_compile_definitions(simio_run_test PRIVATE MU_SCENARIO_LIBRARY_DIR="${MU_SCENARIO_LIBRARY_DIR}")

# mu_sim's command line: exit codes, messages, output files, determinism across processes.
foreach(case bad_input determinism road_modes cars)
  add_test(NAME simio.mu_sim_cli.${case}
    COMMAND ${CMAKE_COMMAND} -DMU_SIM=$<TARGET_FILE:mu_sim> -DLIBRARY=${MU_SCENARIO_LIBRARY_DIR}
            -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/cli -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_${case} -DCASE=${case}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/mu_sim_cli_test.cmake)
  set_tests_properties(simio.mu_sim_cli.${case} PROPERTIES TIMEOUT 300)
endforeach()
