# Runs one command and checks its exit status and output, for command-line tests where ctest's
# PASS_REGULAR_EXPRESSION alone would ignore the exit status.
#   cmake -DPROGRAM=<exe> -DARGS="a|b|c" -DEXPECT_EXIT=<n> [-DEXPECT_STDERR=<regex>] [-DREJECT_STDERR=<regex>]
#         [-DEXPECT_STDOUT=<regex>] [-DWRITE_FILES="f|g" -DWRITE_TEXTS="t|u" [-DUNCHANGED=ON]]
#         [-DSYMLINK=<path>] [-DHARD_LINK=<path>] [-DABSENT="p|q"] [-DSTDIN=<file>] -P run_and_check.cmake
# A process killed by a signal reports a text instead of a number, so a crash never matches EXPECT_EXIT.
# The test makes the inputs it needs instead of keeping copies of bad files: each of WRITE_FILES is written
# first with its WRITE_TEXTS entry, in which \n and \r stand for LF and CR; SYMLINK and HARD_LINK are made
# as links to the first of them. After the run, UNCHANGED requires every written file to hold its text
# still, and ABSENT that no file (nor a temporary "<file>.partial-*") is there.

string(REPLACE "|" ";" files "${WRITE_FILES}")
string(REPLACE "|" ";" texts "${WRITE_TEXTS}")
foreach(file text IN ZIP_LISTS files texts)
  string(REPLACE "\\n" "\n" text "${text}")
  string(REPLACE "\\r" "\r" text "${text}")
  file(WRITE ${file} "${text}")
  list(APPEND contents "${text}")
endforeach()
foreach(kind SYMLINK HARD_LINK)
  if(DEFINED ${kind})
    list(GET files 0 target)
    file(REMOVE ${${kind}})
    if(kind STREQUAL "SYMLINK")
      file(CREATE_LINK ${target} ${${kind}} SYMBOLIC)
    else()
      file(CREATE_LINK ${target} ${${kind}})
    endif()
  endif()
endforeach()
string(REPLACE "|" ";" absent "${ABSENT}")
foreach(file ${absent})
  file(REMOVE ${file})
endforeach()

string(REPLACE "|" ";" arguments "${ARGS}")
set(input_option)
if(DEFINED STDIN)
  set(input_option INPUT_FILE ${STDIN})
endif()
execute_process(COMMAND ${PROGRAM} ${arguments} ${input_option}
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
if(UNCHANGED)
  foreach(file text IN ZIP_LISTS files contents)
    file(READ ${file} now)
    if(NOT now STREQUAL text)
      message(FATAL_ERROR "${file} was changed by the run")
    endif()
  endforeach()
endif()
foreach(file ${absent})
  file(GLOB partial ${file}.partial-*)
  if(EXISTS ${file} OR partial)
    message(FATAL_ERROR "the run left ${file} ${partial}")
  endif()
endforeach()
