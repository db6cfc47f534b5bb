# Contract tests: the DBC against the matrix page data/can_matrix.md, the generated codec against the
# independent conformance vectors, and the E2E Profile 1 library. Data copies live in data/ so the project
# tests without the customer's originals.

set(MU_CONTRACT_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# Like mu_add_gtest, plus the "contract." prefix that keeps these tests selectable with `ctest -R contract`.
function(mu_add_contract_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main mu_warnings)
  target_compile_definitions(${name} PRIVATE MU_CONTRACT_DATA_DIR="${MU_CONTRACT_DATA_DIR}")
  gtest_discover_tests(${name} TEST_PREFIX contract. DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 600)
endfunction()

mu_add_contract_gtest(contract_e2e_p1_test SOURCES e2e_p1_test.cpp LIBS mu_e2e)
mu_add_contract_gtest(contract_vectors_test SOURCES vectors_test.cpp LIBS mu_ecu_codec mu_e2e)

# The DBC against the page, with the project's own small readers (py/), one ctest per unittest class.
set(contract_py_env
  PYTHONDONTWRITEBYTECODE=1
  MU_DBC=${PROJECT_SOURCE_DIR}/can_dbc/mu_ecu.dbc
  MU_MATRIX=${MU_CONTRACT_DATA_DIR}/can_matrix.md
  MU_VECTORS=${MU_CONTRACT_DATA_DIR}/can_matrix_vectors.tsv
  MU_SHARED=${PROJECT_SOURCE_DIR}/../shared)
foreach(suite MatrixReaderTest DbcMatchesMatrixTest DataCopyTest ComparisonCanFailTest)
  add_test(NAME contract.dbc.${suite}
           COMMAND ${Python3_EXECUTABLE} run_suite.py test_dbc_contract.${suite}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/py)
  set_tests_properties(contract.dbc.${suite} PROPERTIES ENVIRONMENT "${contract_py_env}" SKIP_RETURN_CODE 77 TIMEOUT 120)
endforeach()
