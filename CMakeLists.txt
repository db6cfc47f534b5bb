cmake_minimum_required(VERSION 3.25)
project(mu_ecu VERSION 0.1.0 DESCRIPTION "Road peak adhesion (mu_peak) estimator ECU" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(toolchain/ProjectOptions.cmake)

# Host builds carry the tests, tools and simulator; cross builds carry only what runs on the target.
if(CMAKE_CROSSCOMPILING)
  set(MU_TARGET_BUILD ON)
else()
  set(MU_TARGET_BUILD OFF)
endif()
option(MU_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(MU_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter)
mu_find_eigen()

add_subdirectory(can_dbc)
add_subdirectory(hal)
add_subdirectory(estimator)
add_subdirectory(firmware)
if(NOT MU_TARGET_BUILD)
  add_subdirectory(host_sim)
endif()

# Host: the whole suite. Cross: only the target checks (symbol table, QEMU runs), which need the cross build.
if(MU_BUILD_TESTS)
  enable_testing()
  if(MU_TARGET_BUILD)
    add_subdirectory(tests/target)
  else()
    add_subdirectory(tests)
  endif()
endif()
