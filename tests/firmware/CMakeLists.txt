# The ECU application (firmware/app) on the host: scheduler on a simulated clock, RX monitor rules,
# conditioning, publisher, degraded modes, and the whole Ecu fed with codec-encoded frames.

# Like mu_add_gtest, plus the "firmware." prefix that keeps these tests selectable with `ctest -R firmware`.
function(mu_add_firmware_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main mu_warnings)
  gtest_discover_tests(${name} TEST_PREFIX firmware. DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 600)
endfunction()

mu_add_firmware_gtest(firmware_scheduler_test SOURCES scheduler_test.cpp LIBS mu_firmware_app)
mu_add_firmware_gtest(firmware_rx_test
  SOURCES rx_monitor_test.cpp rx_content_test.cpp rx_inputs_test.cpp
  LIBS mu_firmware_app)
mu_add_firmware_gtest(firmware_signal_path_test
  SOURCES conditioning_test.cpp publisher_test.cpp degraded_modes_test.cpp
  LIBS mu_firmware_app)
mu_add_firmware_gtest(firmware_ecu_test SOURCES ecu_test.cpp LIBS mu_firmware_app)
