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
