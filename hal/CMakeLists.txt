# Hardware abstraction: the CAN frame type, candump log I/O, and (later) ports, clock and storage.

# candump log parser/formatter and streaming reader/writer: pure C++ over ByteSource/ByteSink, so it is
# built for the target too (semihosting replay).
add_library(mu_canlog STATIC src/candump_log.cpp)
target_include_directories(mu_canlog PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mu_canlog PRIVATE mu_warnings)

if(NOT CMAKE_CROSSCOMPILING)
  # FILE* adapters for host tools and tests.
  add_library(mu_canlog_stdio STATIC src/stdio_stream.cpp)
  target_include_directories(mu_canlog_stdio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(mu_canlog_stdio PRIVATE mu_warnings)

  # Calibration file loader (JSON): host tools and tests read est::Calibration from a file; the target
  # keeps the compiled-in defaults.
  find_package(nlohmann_json 3 REQUIRED)
  add_library(mu_calibration_json STATIC src/calibration_json.cpp)
  target_include_directories(mu_calibration_json PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(mu_calibration_json PUBLIC mu_estimator PRIVATE nlohmann_json::nlohmann_json mu_warnings)
endif()

# CAN ports. Replay runs on virtual time over ByteSource/ByteSink (host and target); the loopback is the
# test double; SocketCAN and the POSIX clocks are the live host ECU's.
add_library(mu_hal_replay STATIC src/replay_port.cpp)
target_include_directories(mu_hal_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mu_hal_replay PUBLIC mu_canlog PRIVATE mu_warnings)

# slcan codec and the CAN port over a SerialLink (a UART on the target, a socket or a test double on the
# host): fixed buffers, no heap, so host and cross builds both carry it.
add_library(mu_hal_slcan STATIC src/slcan.cpp src/slcan_port.cpp)
target_include_directories(mu_hal_slcan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mu_hal_slcan PRIVATE mu_warnings)

add_library(mu_hal_loopback INTERFACE)
target_include_directories(mu_hal_loopback INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

if(NOT CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_library(mu_hal_socketcan STATIC src/socketcan_port.cpp src/host_clock.cpp)
  target_include_directories(mu_hal_socketcan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(mu_hal_socketcan PRIVATE mu_warnings)
endif()

# The MPS2 board (QEMU mps2-an386/an500): timers, CMSDK UART, semihosting. Cross builds only.
if(CMAKE_CROSSCOMPILING)
  add_subdirectory(board/mps2)
endif()
