# Checks of the cross-built firmware: what is linked in, and whether it runs under QEMU.
# On the host only the harness's own tests (the slcan streamer against an in-process fake adapter).
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME target.slcan_stream_unittest
           COMMAND Python3::Interpreter -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -p test_slcan_stream.py)
  set_tests_properties(target.slcan_stream_unittest PROPERTIES TIMEOUT 120)
  return()
endif()

find_program(MU_QEMU_ARM qemu-system-arm REQUIRED)

# No heap in the image: allocation entry points must be absent. On the single-precision M4F, double-precision
# soft-float helpers (__aeabi_d*) mean a double slipped into the code.
set(forbidden "malloc|_malloc_r|calloc|realloc|free|_free_r|_sbrk|_sbrk_r|_Znwj|_Znaj|_ZnwjRKSt9nothrow_t")
if(MU_CPU STREQUAL "cortex-m4f")
  string(APPEND forbidden "|__aeabi_d[a-z0-9]*")
endif()
foreach(image mu_fw_selftest mu_fw_replay mu_fw_profile mu_fw_slcan)
  add_test(NAME target.no_heap_symbols.${image}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh ${CMAKE_NM} $<TARGET_FILE:${image}> "${forbidden}")
endforeach()
# The check itself, on an object that allocates and uses double: it must fail there.
add_library(target_forbidden_calls OBJECT data/forbidden_calls.cpp)
add_test(NAME target.no_heap_symbols.detects_malloc
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh ${CMAKE_NM} $<TARGET_OBJECTS:target_forbidden_calls> "malloc")
set_tests_properties(target.no_heap_symbols.detects_malloc PROPERTIES WILL_FAIL TRUE)
if(MU_CPU STREQUAL "cortex-m4f")  # the M7's FPU computes in double itself: no helper call to find there
  add_test(NAME target.no_heap_symbols.detects_double
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh ${CMAKE_NM} $<TARGET_OBJECTS:target_forbidden_calls> "__aeabi_d[a-z0-9]*")
  set_tests_properties(target.no_heap_symbols.detects_double PROPERTIES WILL_FAIL TRUE)
endif()

add_test(NAME target.qemu.codec_selftest
         COMMAND ${MU_QEMU_ARM} -M ${MU_QEMU_MACHINE} -nographic -monitor none -serial null
                 -semihosting-config enable=on,target=native -kernel $<TARGET_FILE:mu_fw_selftest>)
set_tests_properties(target.qemu.codec_selftest PROPERTIES TIMEOUT 60 PASS_REGULAR_EXPRESSION "selftest MUE_RoadFriction 6C35525319E13603 PASS")

# HIL on the target: scenario logs through the image under QEMU (semihosting replay, -icount shift=0) against
# the host build on the same logs, scored by mu_eval (target_hil.py). It uses the host preset's tools.
set(MU_HOST_BUILD_DIR ${PROJECT_SOURCE_DIR}/build/host CACHE PATH "build tree of the host preset (mu_sim, mu_ecu, mu_eval, mu_decode)")
set(library ${PROJECT_SOURCE_DIR}/host_sim/scenario/library)
set(hil_scenarios ${library}/paper_straight_braking.json ${library}/paper_straight_35kph.json ${library}/paper_circle_braking.json)
set(hil_work ${CMAKE_CURRENT_BINARY_DIR}/hil_replay)
add_test(NAME target.hil.replay_matches_host
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/target_hil.py
                 --mu-sim ${MU_HOST_BUILD_DIR}/host_sim/tools/mu_sim --mu-ecu ${MU_HOST_BUILD_DIR}/firmware/host/mu_ecu
                 --mu-eval ${MU_HOST_BUILD_DIR}/host_sim/eval_tools/mu_eval --mu-decode ${MU_HOST_BUILD_DIR}/can_dbc/mu_decode
                 --dbc ${PROJECT_SOURCE_DIR}/can_dbc/mu_ecu.dbc --qemu ${MU_QEMU_ARM} --machine ${MU_QEMU_MACHINE}
                 --image $<TARGET_FILE:mu_fw_replay> --work ${hil_work} ${hil_scenarios})
set_tests_properties(target.hil.replay_matches_host PROPERTIES TIMEOUT 1800 FIXTURES_SETUP target_cost_logs)

# The real-time image with its CAN bus as slcan over UART0 (a Unix socket): one scenario streamed in real
# time, the returned frames checked (slcan_hil.py). RUN_SERIAL: it runs on wall-clock time.
add_test(NAME target.hil.slcan_stream
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/slcan_hil.py --qemu ${MU_QEMU_ARM} --machine ${MU_QEMU_MACHINE}
                 --image $<TARGET_FILE:mu_fw_slcan> --mu-decode ${MU_HOST_BUILD_DIR}/can_dbc/mu_decode
                 --mu-ecu ${MU_HOST_BUILD_DIR}/firmware/host/mu_ecu --stream ${CMAKE_CURRENT_SOURCE_DIR}/slcan_stream.py
                 --log ${hil_work}/paper_straight_35kph_consistent.log --work ${CMAKE_CURRENT_BINARY_DIR}/hil_slcan)
set_tests_properties(target.hil.slcan_stream PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE FIXTURES_REQUIRED target_cost_logs)

# Cost on the target from the HIL run's cost files: at most 60 000 instructions per estimator step (under 4 %
# of a 168 MHz Cortex-M4F at 100 Hz).
set(cost_files)
foreach(scenario ${hil_scenarios})
  get_filename_component(stem ${scenario} NAME_WE)
  list(APPEND cost_files ${hil_work}/${stem}_consistent_cost.txt)
endforeach()
add_test(NAME target.cost.instructions_per_step
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cost_report.py --step-limit 60000
                 --json ${CMAKE_CURRENT_BINARY_DIR}/cost_${MU_CPU}.json ${cost_files})
set_tests_properties(target.cost.instructions_per_step PROPERTIES TIMEOUT 120 FIXTURES_REQUIRED target_cost_logs)
# Where the instructions of a step go: mu_fw_profile (the estimator's probes compiled in) on one HIL log.
add_test(NAME target.cost.profile
         COMMAND ${MU_QEMU_ARM} -M ${MU_QEMU_MACHINE} -nographic -monitor none -serial null
                 -icount shift=0,align=off,sleep=off
                 -semihosting-config enable=on,target=native,arg=mu_fw_profile,arg=paper_straight_braking_consistent.log,arg=profile_output.log
                 -kernel $<TARGET_FILE:mu_fw_profile>
         WORKING_DIRECTORY ${hil_work})
set_tests_properties(target.cost.profile PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED target_cost_logs
                     PASS_REGULAR_EXPRESSION "profile: step calls [1-9]")

# Worst-case stack (call graph from -fcallgraph-info) and flash/RAM from the image (toolchain/analysis).
# The product image (slcan) and the replay image are held to the issue's budget: flash at most 128 KiB,
# static RAM plus the worst-case stack at most 32 KiB; the stack must fit the linker's 16 KiB reserve.
include(${CMAKE_CURRENT_SOURCE_DIR}/analysis/analysis.cmake)
mu_add_footprint_checks(mu_fw_selftest FLASH_LIMIT 8192 RAM_LIMIT 4096 STACK_LIMIT 2048)
foreach(image mu_fw_slcan mu_fw_replay)
  mu_add_footprint_checks(${image} FLASH_LIMIT 131072 RAM_LIMIT 32768 STACK_LIMIT 16384)
endforeach()
