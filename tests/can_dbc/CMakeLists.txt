# Tests of the DBC generator (can_dbc/dbcgen), the bit primitive (can_dbc/include/can_dbc/bits.hpp)
# and the generated codecs. Every ctest name starts with "dbc.".

# mu_add_gtest without a name prefix; this area's tests carry "dbc." in front of the GoogleTest name.
function(mu_dbc_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/random)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main mu_warnings)
  gtest_discover_tests(${name} TEST_PREFIX "dbc." DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 600)
endfunction()

# Codecs of the hand-written DBCs (cantools vectors, docs/background.md 2.4, plus a grammar tour).
set(dbc_dir ${CMAKE_CURRENT_SOURCE_DIR}/dbc)
mu_dbc_codec(dbc_motohawk_codec DBC ${dbc_dir}/motohawk.dbc NAMESPACE mu::dbc_test::motohawk HEADER motohawk.hpp)
mu_dbc_codec(dbc_padding_codec DBC ${dbc_dir}/padding_bit_order.dbc NAMESPACE mu::dbc_test::padding
             HEADER padding_bit_order.hpp)
mu_dbc_codec(dbc_signed_codec DBC ${dbc_dir}/signed.dbc NAMESPACE mu::dbc_test::signed_vectors HEADER signed.hpp)
mu_dbc_codec(dbc_multiplex_codec DBC ${dbc_dir}/multiplex.dbc NAMESPACE mu::dbc_test::multiplex HEADER multiplex.hpp)
mu_dbc_codec(dbc_floating_codec DBC ${dbc_dir}/floating_point.dbc NAMESPACE mu::dbc_test::floating
             HEADER floating_point.hpp)
mu_dbc_codec(dbc_features_codec DBC ${dbc_dir}/features.dbc NAMESPACE mu::dbc_test::features HEADER features.hpp)

# A random DBC (fixed seed) and the layout table the round-trip test checks it against.
set(random_dir ${CMAKE_CURRENT_BINARY_DIR}/random)
set(random_dbc ${random_dir}/random.dbc)
set(random_layout ${random_dir}/random_layout.inc)
add_custom_command(
  OUTPUT ${random_dbc} ${random_layout}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${random_dir}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gen_random_dbc.py --seed 20240617 --messages 100
          --dbc ${random_dbc} --layout ${random_layout}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gen_random_dbc.py
  COMMENT "random DBC for the generator round-trip test"
  VERBATIM)
mu_dbc_codec(dbc_random_codec DBC ${random_dbc} NAMESPACE mu::dbc_test::random HEADER random_dbc.hpp)

set(dbc_vector_codecs dbc_motohawk_codec dbc_padding_codec dbc_signed_codec dbc_multiplex_codec
    dbc_floating_codec)

mu_dbc_gtest(dbc_vectors_test SOURCES vectors_test.cpp LIBS ${dbc_vector_codecs})
mu_dbc_gtest(dbc_features_test SOURCES features_test.cpp generated_instantiation_test.cpp
             LIBS ${dbc_vector_codecs} dbc_features_codec dbc_random_codec)
mu_dbc_gtest(dbc_bits_property_test SOURCES bits_property_test.cpp scaling_test.cpp LIBS mu_can_bits)
mu_dbc_gtest(dbc_random_roundtrip_test SOURCES random_roundtrip_test.cpp ${random_layout} LIBS dbc_random_codec)

# Generator behaviour: refusals with file:line: error: reason, CRLF + cp1252 input, determinism.
add_test(NAME dbc.dbcgen.unittest
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_dbcgen.py --dbcgen ${MU_DBCGEN}
                 --dbc-dir ${dbc_dir})
set_tests_properties(dbc.dbcgen.unittest PROPERTIES TIMEOUT 300)

# The generated headers must also compile warning-free with clang and for the Cortex-M target.
set(generated_includes
    -I${CMAKE_SOURCE_DIR}/can_dbc/include -I${CMAKE_CURRENT_SOURCE_DIR})
foreach(codec ${dbc_vector_codecs} dbc_features_codec dbc_random_codec)
  list(APPEND generated_includes -I${CMAKE_CURRENT_BINARY_DIR}/generated/${codec})
endforeach()
set(strict_flags -std=c++17 -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow -Wdouble-promotion
    -Wold-style-cast -Wundef -Wcast-align -Wnull-dereference -Werror)
find_program(MU_DBC_CLANGXX NAMES clang++-14 clang++)
if(MU_DBC_CLANGXX)
  add_test(NAME dbc.generated.compiles_with_clang
           COMMAND ${MU_DBC_CLANGXX} ${strict_flags} ${generated_includes} -c
                   ${CMAKE_CURRENT_SOURCE_DIR}/generated_compile_check.cpp
                   -o ${CMAKE_CURRENT_BINARY_DIR}/generated_compile_check_clang.o)
endif()
find_program(MU_DBC_ARM_GXX NAMES arm-none-eabi-g++)
if(MU_DBC_ARM_GXX)
  add_test(NAME dbc.generated.compiles_for_cortex_m4f
           COMMAND ${MU_DBC_ARM_GXX} ${strict_flags} -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
                   -fno-exceptions -fno-rtti -Os ${generated_includes} -c
                   ${CMAKE_CURRENT_SOURCE_DIR}/generated_compile_check.cpp
                   -o ${CMAKE_CURRENT_BINARY_DIR}/generated_compile_check_m4f.o)
endif()

# mu_decode on inputs the tests write themselves: the reason a log cannot be read, the CAN FD frames that
# the ECU ignores, and CR-only line endings.
if(TARGET mu_decode)
  set(decode_dir ${CMAKE_CURRENT_BINARY_DIR}/mu_decode)
  file(MAKE_DIRECTORY ${decode_dir})
  mu_cli_test(dbc.mu_decode.directory PROGRAM $<TARGET_FILE:mu_decode> EXIT 1 ARGS ${decode_dir}
    STDERR "mu_decode: cannot read [^\n]*/mu_decode: Is a directory\n")
  mu_cli_test(dbc.mu_decode.fd_frame_ignored PROGRAM $<TARGET_FILE:mu_decode> EXIT 0 ARGS ${decode_dir}/fd.log
    WRITE_FILES ${decode_dir}/fd.log
    WRITE_TEXTS "(1.000000) can0 0B0##00011223344556677\\n(1.001000) can0 0B0#0011223344556677\\n"
    STDOUT "ESC_WheelSpeeds_F +ignored \\(CAN FD frame: the ECU takes classical data frames only\\)\n[^\n]*ESC_WheelSpeeds_F +[A-Z][a-z]"
    STDERR "2 frames, 0 malformed lines, 0 unknown IDs, [0-9]+ E2E errors, 1 ignored frames\n")
  mu_cli_test(dbc.mu_decode.cr_only_line_endings PROGRAM $<TARGET_FILE:mu_decode> EXIT 0 ARGS ${decode_dir}/cr.log
    WRITE_FILES ${decode_dir}/cr.log WRITE_TEXTS "(1.000000) can0 0B0#00\\r(1.001000) can0 0B0#00\\r"
    STDERR "cr.log:1: error: no line ending \\(CR-only line endings\\) \\(line skipped\\)\n")
endif()
