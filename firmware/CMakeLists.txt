# The ECU application (app/), the host ECU executable mu_ecu (host/), and for the Cortex-M targets the
# start-up, board linker scripts, the target images (target/) and an on-target codec self-test (selftest/).
add_subdirectory(app)

if(MU_TARGET_BUILD)
  string(REPLACE "-" "_" board ${MU_QEMU_MACHINE})
  set(MU_LINKER_DIR ${CMAKE_CURRENT_SOURCE_DIR}/target/linker)
  set(MU_LINKER_SCRIPT ${MU_LINKER_DIR}/${board}.ld)

  add_library(mu_target_startup OBJECT target/startup.cpp)
  target_link_libraries(mu_target_startup PUBLIC mu_board_mps2 PRIVATE mu_warnings)

  # mu_add_firmware(<name> <sources...>): a bootable ELF for the preset's board, with a map file.
  function(mu_add_firmware name)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE mu_target_startup mu_warnings)
    # --emit-relocs keeps the relocations in the ELF (not in the loaded image): the stack analysis reads the
    # exact set of function addresses taken from them (toolchain/analysis/stack_usage.py).
    target_link_options(${name} PRIVATE -T${MU_LINKER_SCRIPT} -L${MU_LINKER_DIR} -Wl,-Map=$<TARGET_FILE:${name}>.map
                        -Wl,--emit-relocs)
    set_target_properties(${name} PROPERTIES LINK_DEPENDS "${MU_LINKER_SCRIPT};${MU_LINKER_DIR}/cortex_m_sections.ld")
  endfunction()

  mu_add_firmware(mu_fw_selftest selftest/codec_selftest.cpp)
  target_link_libraries(mu_fw_selftest PRIVATE mu_ecu_codec mu_e2e)

  # The ECU on a candump log read from the debug host over semihosting (the target HIL test's image).
  mu_add_firmware(mu_fw_replay target/replay_main.cpp)
  target_link_libraries(mu_fw_replay PRIVATE mu_firmware_app mu_hal_replay mu_board_mps2)
  # The same with the estimator's profiling probes: where the instructions of a step go.
  mu_add_firmware(mu_fw_profile target/replay_main.cpp target/profile_probes.cpp)
  target_link_libraries(mu_fw_profile PRIVATE mu_firmware_app_profiled mu_hal_replay mu_board_mps2)
  # The ECU in real time on the board timer with its CAN bus as slcan over UART0: the product image.
  mu_add_firmware(mu_fw_slcan target/slcan_main.cpp)
  target_link_libraries(mu_fw_slcan PRIVATE mu_firmware_app mu_hal_slcan mu_board_mps2)
endif()

if(NOT MU_TARGET_BUILD)
  add_subdirectory(host)
endif()
