find_package(GTest REQUIRED)
include(GoogleTest)

# mu_add_gtest(<name> SOURCES <files...> [LIBS <targets...>])
function(mu_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main mu_warnings)
  # Generous: the one-hour estimator run takes minutes in the unoptimised sanitizer build.
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 1800)
endfunction()

# mu_cli_test(<test name> PROGRAM <exe> EXIT <n> ARGS <args...> [STDERR <regex>] [REJECT <regex>]
#             [STDOUT <regex>] [WRITE_FILES <files...> WRITE_TEXTS <texts...> [UNCHANGED]]
#             [SYMLINK <path>] [HARD_LINK <path>] [ABSENT <files...>] [STDIN <file>] [TIMEOUT <seconds>])
# Runs a program through hal_ports/run_and_check.cmake, which checks its exit status and its output, writes
# the test's own input files first and checks the files afterwards (see there).
set(MU_RUN_AND_CHECK ${CMAKE_CURRENT_SOURCE_DIR}/hal_ports/run_and_check.cmake)
function(mu_cli_test name)
  cmake_parse_arguments(ARG "UNCHANGED" "PROGRAM;EXIT;STDERR;REJECT;STDOUT;SYMLINK;HARD_LINK;STDIN;TIMEOUT"
                        "ARGS;WRITE_FILES;WRITE_TEXTS;ABSENT" ${ARGN})
  set(definitions -DEXPECT_EXIT=${ARG_EXIT} -DUNCHANGED=${ARG_UNCHANGED})
  foreach(option STDERR STDOUT)
    if(DEFINED ARG_${option})
      list(APPEND definitions "-DEXPECT_${option}=${ARG_${option}}")
    endif()
  endforeach()
  if(DEFINED ARG_REJECT)
    list(APPEND definitions "-DREJECT_STDERR=${ARG_REJECT}")
  endif()
  foreach(option SYMLINK HARD_LINK STDIN)
    if(DEFINED ARG_${option})
      list(APPEND definitions "-D${option}=${ARG_${option}}")
    endif()
  endforeach()
  foreach(list ARGS WRITE_FILES WRITE_TEXTS ABSENT)
    string(REPLACE ";" "|" joined "${ARG_${list}}")
    list(APPEND definitions "-D${list}=${joined}")
  endforeach()
  if(NOT DEFINED ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DPROGRAM=${ARG_PROGRAM} ${definitions} -P ${MU_RUN_AND_CHECK})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT})
endfunction()

# mu_add_test_areas(): every sub-folder of the current folder with a CMakeLists.txt is one test area.
macro(mu_add_test_areas)
  file(GLOB test_areas LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
  foreach(area ${test_areas})
    if(IS_DIRECTORY ${area} AND EXISTS ${area}/CMakeLists.txt)
      add_subdirectory(${area})
    endif()
  endforeach()
endmacro()

mu_add_test_areas()
