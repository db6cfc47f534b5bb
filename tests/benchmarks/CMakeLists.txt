# Google Benchmarks: run by hand (figures in the README), plus a one-iteration smoke run in ctest so
# that they keep building and running.
find_package(benchmark REQUIRED)

add_executable(mu_estimator_benchmark estimator_benchmark.cpp)
target_link_libraries(mu_estimator_benchmark PRIVATE mu_estimator benchmark::benchmark mu_warnings)
add_test(NAME benchmark.estimator_step.smoke COMMAND mu_estimator_benchmark --benchmark_min_time=0.01)
