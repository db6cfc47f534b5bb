# Every reference to a page of docs/ (docs/method.md 1.4, docs/can_interface.md 3, ...) in the sources,
# CMake files, scripts and Markdown resolves to an existing page and heading, and no path outside the
# repository remains (check_references.py). Label "docs": `ctest -L docs`.
add_test(NAME docs.references
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_references.py ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.references PROPERTIES LABELS docs TIMEOUT 60)
