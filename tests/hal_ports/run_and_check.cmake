# Runs one command and checks its exit status and output, for command-line tests where ctest's
# PASS_REGULAR_EXPRESSION alone would ignore the exit status.
#   cmake -DPROGRAM=<exe> -DARGS="a|b|c" -DEXPECT_EXIT=<n> [-DEXPECT_STDERR=<regex>] [-DREJECT_STDERR=<regex>]
#         [-DEXPECT_STDOUT=<regex>] -P run_and_check.cmake
# A process killed by a signal reports a text instead of a number, so a crash never matches EXPECT_EXIT.

string(REPLACE "|" ";" arguments "${ARGS}")
execute_process(COMMAND ${PROGRAM} ${arguments}
  RESULT_VARIABLE status OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr TIMEOUT 120)
message(STATUS "exit status: ${status}\n--- stdout\n${stdout}--- stderr\n${stderr}---")
if(NOT status STREQUAL "${EXPECT_EXIT}")
  message(FATAL_ERROR "exit status ${status}, expected ${EXPECT_EXIT}")
endif()
if(DEFINED EXPECT_STDERR AND NOT stderr MATCHES "${EXPECT_STDERR}")
  message(FATAL_ERROR "stderr does not match: ${EXPECT_STDERR}")
endif()
if(DEFINED REJECT_STDERR AND stderr MATCHES "${REJECT_STDERR}")
  message(FATAL_ERROR "stderr matches what it must not: ${REJECT_STDERR}")
endif()
if(DEFINED EXPECT_STDOUT AND NOT stdout MATCHES "${EXPECT_STDOUT}")
  message(FATAL_ERROR "stdout does not match: ${EXPECT_STDOUT}")
endif()
