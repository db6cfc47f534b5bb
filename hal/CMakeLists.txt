# Hardware abstraction: the CAN frame type, candump log I/O, and (later) ports, clock and storage.
add_library(mu_canlog STATIC src/candump_log.cpp)
target_include_directories(mu_canlog PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mu_canlog PRIVATE mu_warnings)
