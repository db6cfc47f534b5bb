# HIL on a real Linux CAN stack: Debian's kernel under qemu-system-x86_64 with vcan, can-utils and a static
# mu_ecu (run_vcan_hil.sh). Label "hil": it downloads the kernel package once (about 70 MB, kept in the
# build tree) and takes about a minute; `ctest -LE hil` leaves it out. Missing tools or no package
# mirror: SKIPPED with the reason.

if(TARGET mu_ecu_static AND TARGET mu_sim)
  add_test(NAME hil.qemu_vcan
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_vcan_hil.sh --mu-ecu $<TARGET_FILE:mu_ecu_static>
            --mu-sim $<TARGET_FILE:mu_sim> --work ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(hil.qemu_vcan PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS hil)
endif()
