# Simulated sensors and bus: noise, latency and frame timing, input frame encoding through the generated
# codec and E2E, fault injection, and the candump log and fault CSV writers. Host only.
add_library(mu_sim_sensors STATIC
  src/random_source.cpp
  src/input_frames.cpp
  src/sensor_model.cpp
  src/fault_plan.cpp
  src/bus_log.cpp)
target_include_directories(mu_sim_sensors PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mu_sim_sensors
  PUBLIC mu_canlog
  PRIVATE mu_ecu_codec mu_e2e mu_warnings)
