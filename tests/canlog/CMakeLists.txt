# candump log I/O tests. GoogleTest names are canlog.<Test>, so `ctest -R '^canlog\.'` selects this area.

mu_add_gtest(canlog_format_parse_test
  SOURCES test_can_frame.cpp test_parse_line.cpp test_format_line.cpp
  LIBS mu_canlog)

mu_add_gtest(canlog_reader_test
  SOURCES test_log_reader.cpp test_round_trip.cpp
  LIBS mu_canlog mu_canlog_stdio)

# Own executable: it replaces the global operator new to count allocations.
mu_add_gtest(canlog_no_allocation_test
  SOURCES test_no_allocation.cpp
  LIBS mu_canlog)

# The fuzz target with a deterministic mutation driver, for any compiler; most useful under host-asan.
add_executable(canlog_fuzz_driver fuzz_candump_reader.cpp fuzz_driver_main.cpp)
target_link_libraries(canlog_fuzz_driver PRIVATE mu_canlog mu_warnings)
add_test(NAME canlog.fuzz_mutation_driver
  COMMAND canlog_fuzz_driver --seconds 15 --iterations 300000 --seed 1 ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set_tests_properties(canlog.fuzz_mutation_driver PROPERTIES TIMEOUT 120)

# libFuzzer build (host-fuzz preset, clang). The parser is compiled into the fuzzer itself so that it carries
# the coverage instrumentation; mu_canlog stays uninstrumented for everything else.
if(MU_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MU_FUZZ needs clang (libFuzzer); use the host-fuzz preset")
  endif()
  set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_executable(canlog_libfuzzer_candump_reader fuzz_candump_reader.cpp ${PROJECT_SOURCE_DIR}/hal/src/candump_log.cpp)
  target_include_directories(canlog_libfuzzer_candump_reader PRIVATE ${PROJECT_SOURCE_DIR}/hal/include)
  target_compile_options(canlog_libfuzzer_candump_reader PRIVATE ${fuzz_flags} -O1)  # the preset is Debug (-O0)
  target_link_options(canlog_libfuzzer_candump_reader PRIVATE ${fuzz_flags})
  target_link_libraries(canlog_libfuzzer_candump_reader PRIVATE mu_warnings)
  # New inputs go to the build tree; the checked-in seeds are only read.
  set(fuzz_work ${CMAKE_CURRENT_BINARY_DIR}/libfuzzer)
  file(MAKE_DIRECTORY ${fuzz_work}/corpus)
  add_test(NAME canlog.libfuzzer_candump_reader
    COMMAND canlog_libfuzzer_candump_reader -max_total_time=20 -max_len=12000 -timeout=10
            -dict=${CMAKE_CURRENT_SOURCE_DIR}/candump.dict -artifact_prefix=${fuzz_work}/
            ${fuzz_work}/corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
  set_tests_properties(canlog.libfuzzer_candump_reader PROPERTIES TIMEOUT 120)
endif()
