# The ECU application: scheduler, RX monitors, conditioning, estimator task, publisher, diagnostics and
# degraded modes. Built for the host (mu_ecu, tests) and the target alike: no heap, no exceptions, no OS.

add_library(mu_firmware_app STATIC
  conditioning.cpp
  degraded_modes.cpp
  ecu.cpp
  publisher.cpp
  rx_content.cpp
  rx_inputs.cpp
  rx_monitor.cpp
  scheduler.cpp)
# Headers are included as "app/<name>.hpp".
target_include_directories(mu_firmware_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. ${PROJECT_SOURCE_DIR}/hal/include)
target_link_libraries(mu_firmware_app PUBLIC mu_estimator mu_ecu_codec mu_e2e PRIVATE mu_warnings)
