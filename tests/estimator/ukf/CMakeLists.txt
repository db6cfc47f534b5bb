mu_add_gtest(ukf_test
  SOURCES ukf_linear_test.cpp ukf_guard_test.cpp ukf_hold_state_test.cpp ukf_mask_test.cpp
  LIBS mu_estimator)

# Its own executable: EIGEN_RUNTIME_NO_MALLOC and the replaced operator new must not leak into
# (or differ between translation units of) the other tests.
mu_add_gtest(ukf_no_alloc_test
  SOURCES ukf_no_alloc_test.cpp
  LIBS mu_estimator)
