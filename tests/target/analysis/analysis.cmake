# Footprint and worst-case stack analysis of the target images (toolchain/analysis/stack_usage.py, footprint.py):
# the tests of the tools on hand-made fixtures (target.analysis.*), and mu_add_footprint_checks() for the
# firmware images. Included from tests/target/CMakeLists.txt, which is configured in cross builds only.
#
#   mu_add_footprint_checks(<firmware target> FLASH_LIMIT <bytes> RAM_LIMIT <bytes>
#                           [STACK_LIMIT <bytes>] [STACK_ARGS <stack_usage.py options>...])
# adds
#   target.stack.<target>      worst-case stack (reset chain + deepest ISR + exception frame); fails on recursion,
#                              unbounded dynamic stack, or above STACK_LIMIT; writes <target>.stack.json
#   target.footprint.<target>  flash <= FLASH_LIMIT, static RAM + worst-case stack <= RAM_LIMIT, worst-case stack
#                              within the linker script's stack reservation (needs target.stack.<target>)
# The reports and JSON land in ${CMAKE_CURRENT_BINARY_DIR}/analysis/.

find_program(MU_OBJDUMP arm-none-eabi-objdump REQUIRED)
find_program(MU_SIZE arm-none-eabi-size REQUIRED)
find_program(MU_NM arm-none-eabi-nm REQUIRED)
set(MU_ANALYSIS_TOOLS ${PROJECT_SOURCE_DIR}/toolchain/analysis CACHE INTERNAL "footprint/stack analysis scripts")
set(MU_ANALYSIS_OUT ${CMAKE_CURRENT_BINARY_DIR}/analysis CACHE INTERNAL "footprint/stack analysis reports")
file(MAKE_DIRECTORY ${MU_ANALYSIS_OUT})

function(mu_add_footprint_checks target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "FLASH_LIMIT;RAM_LIMIT;STACK_LIMIT" "STACK_ARGS")
  if(NOT arg_FLASH_LIMIT OR NOT arg_RAM_LIMIT)
    message(FATAL_ERROR "mu_add_footprint_checks(${target}): FLASH_LIMIT and RAM_LIMIT are required")
  endif()
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "mu_add_footprint_checks(${target}): unknown arguments ${arg_UNPARSED_ARGUMENTS}")
  endif()
  set(elf $<TARGET_FILE:${target}>)
  set(stack_json ${MU_ANALYSIS_OUT}/${target}.stack.json)
  set(limit)
  if(arg_STACK_LIMIT)
    set(limit --limit ${arg_STACK_LIMIT})
  endif()
  add_test(NAME target.stack.${target}
           COMMAND ${Python3_EXECUTABLE} ${MU_ANALYSIS_TOOLS}/stack_usage.py ${elf} --map ${elf}.map
                   --build-dir ${CMAKE_BINARY_DIR} --objdump ${MU_OBJDUMP} --json ${stack_json} ${limit}
                   ${arg_STACK_ARGS})
  set_tests_properties(target.stack.${target} PROPERTIES FIXTURES_SETUP mu_stack_${target} TIMEOUT 120)
  add_test(NAME target.footprint.${target}
           COMMAND ${Python3_EXECUTABLE} ${MU_ANALYSIS_TOOLS}/footprint.py ${elf} --map ${elf}.map
                   --stack-json ${stack_json} --flash-limit ${arg_FLASH_LIMIT} --ram-limit ${arg_RAM_LIMIT}
                   --objdump ${MU_OBJDUMP} --nm ${MU_NM} --json ${MU_ANALYSIS_OUT}/${target}.footprint.json)
  set_tests_properties(target.footprint.${target} PROPERTIES FIXTURES_REQUIRED mu_stack_${target} TIMEOUT 120)
endfunction()

# Tests of the tools: fixtures compiled and linked by the test itself with this preset's compiler and CPU flags.
if(NOT DEFINED MU_MCU_FLAGS)
  message(FATAL_ERROR "analysis.cmake: MU_MCU_FLAGS (set by toolchain/arm-none-eabi-*.cmake) is not defined")
endif()
foreach(case IN ITEMS stack_chain stack_jump_table stack_options stack_limit stack_recursion stack_cpp_su stack_cpp_ci
                      footprint_fixture footprint_limits)
  add_test(NAME target.analysis.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/run_analysis_tests.py ${case}
                   --work ${MU_ANALYSIS_OUT}/fixtures --cxx ${CMAKE_CXX_COMPILER} --cpu-flags "${MU_MCU_FLAGS}"
                   --tools ${MU_ANALYSIS_TOOLS} --objdump ${MU_OBJDUMP} --nm ${MU_NM} --size ${MU_SIZE})
  set_tests_properties(target.analysis.${case} PROPERTIES TIMEOUT 120)
endforeach()
