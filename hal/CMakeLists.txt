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
endif()
