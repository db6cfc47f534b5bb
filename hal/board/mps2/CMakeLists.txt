# Board HAL of the Arm MPS2 FPGA images as QEMU models them: the cycle timer and clock, the wake-up timer
# (the main loop's sleep until a deadline), the CMSDK UART driver and semihosting (console, host files,
# command line, exit).
add_library(mu_board_mps2 STATIC src/cmsdk_uart.cpp src/cycle_timer.cpp src/semihosting.cpp src/semihosting_file.cpp
            src/wakeup_timer.cpp)
target_include_directories(mu_board_mps2 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/hal/include)
target_link_libraries(mu_board_mps2 PRIVATE mu_warnings)
