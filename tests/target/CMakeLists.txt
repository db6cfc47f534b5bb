# Checks of the cross-built firmware: what is linked in, and whether it runs under QEMU.
if(NOT CMAKE_CROSSCOMPILING)
  return()
endif()

find_program(MU_QEMU_ARM qemu-system-arm REQUIRED)

# No heap in the image: allocation entry points must be absent. On the single-precision M4F, double-precision
# soft-float helpers (__aeabi_d*) mean a double slipped into the code.
set(forbidden "malloc|_malloc_r|calloc|realloc|free|_free_r|_sbrk|_sbrk_r|_Znwj|_Znaj|_ZnwjRKSt9nothrow_t")
if(MU_CPU STREQUAL "cortex-m4f")
  string(APPEND forbidden "|__aeabi_d[a-z0-9]*")
endif()
add_test(NAME target.no_heap_symbols.mu_fw_selftest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh ${CMAKE_NM} $<TARGET_FILE:mu_fw_selftest> "${forbidden}")

add_test(NAME target.qemu.codec_selftest
         COMMAND ${MU_QEMU_ARM} -M ${MU_QEMU_MACHINE} -nographic -monitor none -serial null
                 -semihosting-config enable=on,target=native -kernel $<TARGET_FILE:mu_fw_selftest>)
set_tests_properties(target.qemu.codec_selftest PROPERTIES TIMEOUT 60 PASS_REGULAR_EXPRESSION "selftest MUE_RoadFriction 6C35525319E13603 PASS")
