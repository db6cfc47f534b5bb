# The pure method, header-only and templated over Scalar: Eigen only, no I/O, no OS, no heap, no exceptions.
add_library(mu_estimator INTERFACE)
target_include_directories(mu_estimator INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mu_estimator INTERFACE mu_eigen)
