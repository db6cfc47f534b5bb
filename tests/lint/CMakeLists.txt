# The project's formatting is enforced, not only configured: every C and C++ source of the product and the
# tests must be what clang-format makes of it with the committed .clang-format (label "lint":
# `ctest -L lint`). tests/target/analysis/fixtures holds inputs of the stack analyser whose layout is the
# test data, so it is left as written.
find_program(MU_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(MU_CLANG_FORMAT)
  set(patterns)
  foreach(area can_dbc estimator firmware hal host_sim tests)
    foreach(extension c cpp h hpp)
      list(APPEND patterns ${PROJECT_SOURCE_DIR}/${area}/*.${extension})
    endforeach()
  endforeach()
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${patterns})
  list(FILTER sources EXCLUDE REGEX "/tests/target/analysis/fixtures/")
  add_test(NAME lint.clang_format COMMAND ${MU_CLANG_FORMAT} --dry-run -Werror ${sources})
  set_tests_properties(lint.clang_format PROPERTIES LABELS lint TIMEOUT 120)
endif()
